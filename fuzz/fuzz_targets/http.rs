#![no_main]
// See rotviz_fuzz::http for what this input goes through.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    rotviz_fuzz::http(data);
});
