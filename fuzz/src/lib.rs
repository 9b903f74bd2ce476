//! Helpers shared by the fuzz targets: inputs written to `/dev/shm` for the readers that
//! take a path, and an allocator that turns any single oversized allocation into a crash.

/// The targets' bodies (shared with the stable corpus-replay tests).
pub mod run {
    pub mod c3d;
    pub mod csv;
    pub mod toml;
}

use std::alloc::{GlobalAlloc, Layout, System};
use std::path::PathBuf;
use std::sync::atomic::{AtomicUsize, Ordering};

/// The largest single allocation allowed now (bytes); see [`limit_allocations`].
static LIMIT: AtomicUsize = AtomicUsize::new(usize::MAX);

/// The system allocator, but an allocation larger than [`LIMIT`] aborts the process,
/// which libFuzzer reports as a crash with the input that caused it. This catches the
/// "allocate gigabytes from a header field" class even where the memory is never touched
/// (which `-rss_limit_mb` alone would miss).
pub struct Bounded;

unsafe impl GlobalAlloc for Bounded {
    unsafe fn alloc(&self, layout: Layout) -> *mut u8 {
        check(layout.size());
        System.alloc(layout)
    }
    unsafe fn alloc_zeroed(&self, layout: Layout) -> *mut u8 {
        check(layout.size());
        System.alloc_zeroed(layout)
    }
    unsafe fn dealloc(&self, ptr: *mut u8, layout: Layout) {
        System.dealloc(ptr, layout)
    }
    unsafe fn realloc(&self, ptr: *mut u8, layout: Layout, new_size: usize) -> *mut u8 {
        check(new_size);
        System.realloc(ptr, layout, new_size)
    }
}

fn check(size: usize) {
    let limit = LIMIT.load(Ordering::Relaxed);
    if size > limit {
        // No allocation here: write the message with a fixed buffer, then abort.
        let mut buf = [0u8; 96];
        let msg = b"gaitkit-fuzz: single allocation over the limit: ";
        buf[..msg.len()].copy_from_slice(msg);
        let mut n = msg.len();
        let mut digits = [0u8; 20];
        let mut k = 0;
        let mut s = size;
        loop {
            digits[k] = b'0' + (s % 10) as u8;
            k += 1;
            s /= 10;
            if s == 0 {
                break;
            }
        }
        while k > 0 && n < buf.len() - 1 {
            k -= 1;
            buf[n] = digits[k];
            n += 1;
        }
        buf[n] = b'\n';
        n += 1;
        unsafe {
            libc_write(2, buf.as_ptr(), n);
        }
        std::process::abort();
    }
}

extern "C" {
    #[link_name = "write"]
    fn libc_write(fd: i32, buf: *const u8, count: usize) -> isize;
}

/// Sets the largest single allocation allowed while this input runs: `per_byte` × the
/// input's length + `margin` bytes.
pub fn limit_allocations(input_len: usize, per_byte: usize, margin: usize) {
    LIMIT.store(
        input_len.saturating_mul(per_byte).saturating_add(margin),
        Ordering::Relaxed,
    );
}

/// Writes `data` to `/dev/shm/gaitkit-fuzz-<pid>/<name>` (memory, not disk) and returns
/// the path, for the readers that take a path. One directory per process, so that two
/// targets (or `-jobs`) never share a file.
pub fn to_shm(name: &str, data: &[u8]) -> PathBuf {
    let dir = PathBuf::from(format!("/dev/shm/gaitkit-fuzz-{}", std::process::id()));
    std::fs::create_dir_all(&dir).expect("create the /dev/shm directory");
    let path = dir.join(name);
    std::fs::write(&path, data).expect("write the input to /dev/shm");
    path
}

/// Sets the global allocator of a fuzz target to [`Bounded`].
#[macro_export]
macro_rules! bounded_allocator {
    () => {
        #[global_allocator]
        static ALLOC: $crate::Bounded = $crate::Bounded;
    };
}
