//! Stack painting: at boot the unused stack is filled with a pattern; at the end, the lowest
//! overwritten word gives the high-water mark. With flip-link the stack sits at the bottom of
//! RAM and grows down towards `RAM_START`, so an overflow faults instead of corrupting data.

const PAINT: u32 = 0xC0DE_C0DE;

extern "C" {
    static _stack_start: u32;
}

fn bounds(bottom: usize) -> (usize, usize) {
    // only the address of the linker symbol is taken
    let top = core::ptr::addr_of!(_stack_start) as usize;
    (bottom, top)
}

/// Paints from `bottom` up to a little below the current stack pointer.
pub fn paint(bottom: usize) {
    let sp = cortex_m::register::msp::read() as usize;
    let (lo, _) = bounds(bottom);
    let mut p = lo;
    while p + 4 <= sp - 256 {
        // SAFETY: [bottom, sp - 256) is unused stack below the current frame.
        unsafe { core::ptr::write_volatile(p as *mut u32, PAINT) };
        p += 4;
    }
}

/// The deepest stack use since [`paint`], in bytes, and the stack size.
pub fn high_water(bottom: usize) -> (usize, usize) {
    let (lo, top) = bounds(bottom);
    let mut p = lo;
    // SAFETY: reads within the stack region.
    while p < top && unsafe { core::ptr::read_volatile(p as *const u32) } == PAINT {
        p += 4;
    }
    (top - p, top - lo)
}
