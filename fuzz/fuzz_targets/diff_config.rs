#![no_main]
// See rotviz_fuzz::diff_config for what this input goes through.
libfuzzer_sys::fuzz_target!(|data: &[u8]| {
    rotviz_fuzz::diff_config(data);
});
