//! A postures file (`triceps_sim::PostureLibrary::from_file`) on arbitrary bytes.
#![no_main]
use libfuzzer_sys::fuzz_target;

gaitkit_fuzz::bounded_allocator!();

fuzz_target!(|data: &[u8]| {
    gaitkit_fuzz::limit_allocations(data.len(), 16, 64 << 20);
    let path = gaitkit_fuzz::to_shm("postures.toml", data);
    gaitkit_fuzz::run::toml::postures_toml(&path);
});
