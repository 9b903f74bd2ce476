//! A whole C3D file: gaitkit_fuzz::run::c3d (reader, info, capture, import).
#![no_main]
use libfuzzer_sys::fuzz_target;

gaitkit_fuzz::bounded_allocator!();

fuzz_target!(|data: &[u8]| {
    gaitkit_fuzz::limit_allocations(data.len(), 8, 16 << 20);
    gaitkit_fuzz::run::c3d::c3d(data);
});
