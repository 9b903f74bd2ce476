//! The legs table (`gaitstats::LegsTable::read`) on arbitrary bytes, written to
//! /dev/shm: an error or a table, never a panic.
#![no_main]
use libfuzzer_sys::fuzz_target;

gaitkit_fuzz::bounded_allocator!();

fuzz_target!(|data: &[u8]| {
    gaitkit_fuzz::limit_allocations(data.len(), 16, 64 << 20);
    let path = gaitkit_fuzz::to_shm("legs.csv", data);
    gaitkit_fuzz::run::csv::legs_csv(&path);
});
