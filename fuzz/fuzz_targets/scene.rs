#![no_main]
// See rotviz_fuzz::scene for what this input goes through.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    rotviz_fuzz::scene(data);
});
