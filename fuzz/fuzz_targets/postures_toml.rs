//! A postures file (`triceps_sim::PostureLibrary::from_file`) on arbitrary bytes; a
//! library that parses is also looked up set by set.
#![no_main]
use libfuzzer_sys::fuzz_target;

gaitkit_fuzz::bounded_allocator!();

fuzz_target!(|data: &[u8]| {
    gaitkit_fuzz::limit_allocations(data.len(), 16, 64 << 20);
    let path = gaitkit_fuzz::to_shm("postures.toml", data);
    if let Ok(lib) = triceps_sim::PostureLibrary::from_file(&path) {
        for set in &lib.sets {
            let _ = lib.set(&set.name);
        }
    }
});
