//! Large zeroed grids for the grower, on transparent huge pages where the kernel offers them.
//!
//! The zone grid is read and written at scattered cells (tens of thousands of particles
//! growing at once): with 4 KiB pages nearly every access misses the TLB, as a 512³ grid
//! spans 131,072 pages. Asking for 2 MiB pages (`MADV_HUGEPAGE`, honoured when
//! `/sys/kernel/mm/transparent_hugepage/enabled` is `madvise` or `always`) before the pages
//! are first touched cuts that to 256. Only a hint: where it is refused the grid is the same.

use std::sync::atomic::AtomicU32;

/// `n` zeros, advised onto huge pages before any is touched.
pub(crate) fn zeroed<T: Copy + Default>(n: usize) -> Vec<T> {
    // vec! of zeros allocates zeroed memory (fresh, untouched pages for a large grid).
    let v = vec![T::default(); n];
    advise_huge(v.as_ptr().cast(), std::mem::size_of_val(v.as_slice()));
    v
}

/// [`zeroed`] as atomics, for the parallel grower.
pub(crate) fn zeroed_atomic(n: usize) -> Vec<AtomicU32> {
    let mut v = std::mem::ManuallyDrop::new(zeroed::<u32>(n));
    let (ptr, len, cap) = (v.as_mut_ptr(), v.len(), v.capacity());
    // SAFETY: AtomicU32 has the same size, alignment and bit validity as u32, and the
    // allocation is handed over whole (ManuallyDrop keeps the old Vec from freeing it).
    unsafe { Vec::from_raw_parts(ptr.cast::<AtomicU32>(), len, cap) }
}

/// Asks the kernel to back the 2 MiB-aligned part of `[ptr, ptr + len)` with huge pages.
fn advise_huge(ptr: *const u8, len: usize) {
    #[cfg(target_os = "linux")]
    {
        const HUGE: usize = 2 << 20;
        let start = (ptr as usize).div_ceil(HUGE) * HUGE;
        let end = (ptr as usize + len) / HUGE * HUGE;
        if end > start {
            // SAFETY: the range lies inside one live allocation owned by the caller;
            // MADV_HUGEPAGE changes only how it is backed, never its contents. A refusal
            // (old kernel, THP off) leaves it on normal pages, so the result is ignored.
            unsafe {
                libc::madvise(start as *mut libc::c_void, end - start, libc::MADV_HUGEPAGE);
            }
        }
    }
    #[cfg(not(target_os = "linux"))]
    let _ = (ptr, len);
}

/// Asks the CPU to fetch the cache line holding `r` (no effect on x86_64's results, none at
/// all elsewhere): the grower's phases touch scattered cells, and issuing the fetches for
/// the next few particles ahead of time lets their misses overlap.
#[inline(always)]
pub(crate) fn prefetch<T>(r: &T) {
    #[cfg(target_arch = "x86_64")]
    {
        use std::arch::x86_64::{_mm_prefetch, _MM_HINT_T0};
        // SAFETY: SSE is part of x86_64's baseline; a prefetch never faults and changes
        // no memory, and `r` is a live reference anyway.
        unsafe { _mm_prefetch::<_MM_HINT_T0>((r as *const T).cast::<i8>()) };
    }
    #[cfg(not(target_arch = "x86_64"))]
    let _ = r;
}
