//! An embassy-time driver on SysTick: one interrupt per 1 ms tick, a 64-bit tick counter and
//! embassy's timer queue, all behind a critical section (single core).

use core::cell::{Cell, RefCell};
use core::task::Waker;
use cortex_m::peripheral::syst::SystClkSource;
use cortex_m::peripheral::SYST;
use cortex_m_rt::exception;
use critical_section::Mutex;
use embassy_time_driver::Driver;
use embassy_time_queue_utils::Queue;

struct SysTickDriver {
    ticks: Mutex<Cell<u64>>,
    queue: Mutex<RefCell<Queue>>,
}

embassy_time_driver::time_driver_impl!(static DRIVER: SysTickDriver = SysTickDriver {
    ticks: Mutex::new(Cell::new(0)),
    queue: Mutex::new(RefCell::new(Queue::new())),
});

impl Driver for SysTickDriver {
    fn now(&self) -> u64 {
        critical_section::with(|cs| self.ticks.borrow(cs).get())
    }

    fn schedule_wake(&self, at: u64, waker: &Waker) {
        critical_section::with(|cs| {
            let mut q = self.queue.borrow(cs).borrow_mut();
            // SysTick fires every tick, so the queue is polled at the right time anyway
            q.schedule_wake(at, waker);
        });
    }
}

static RELOAD: Mutex<Cell<u32>> = Mutex::new(Cell::new(0));

/// A fine clock for cost measurements: SysTick counts (core clock periods) since boot. Under QEMU
/// with `-icount shift=0` one instruction takes 1 ns of virtual time, so a count is
/// `1e9 / CORE_HZ` instructions.
pub fn counts() -> u64 {
    critical_section::with(|cs| {
        let reload = u64::from(RELOAD.borrow(cs).get());
        let mut ticks = DRIVER.ticks.borrow(cs).get();
        let cvr = u64::from(SYST::get_current());
        // the counter wrapped but the interrupt has not run yet
        if cortex_m::peripheral::SCB::is_pendst_pending() && cvr > reload / 2 {
            ticks += 1;
        }
        ticks * (reload + 1) + (reload - cvr.min(reload))
    })
}

/// Starts SysTick at 1 kHz from a `core_hz` clock.
pub fn init(mut syst: SYST, core_hz: u32) {
    syst.set_clock_source(SystClkSource::Core);
    critical_section::with(|cs| RELOAD.borrow(cs).set(core_hz / 1000 - 1));
    syst.set_reload(core_hz / 1000 - 1);
    syst.clear_current();
    syst.enable_counter();
    syst.enable_interrupt();
}

#[exception]
fn SysTick() {
    critical_section::with(|cs| {
        let t = DRIVER.ticks.borrow(cs).get() + 1;
        DRIVER.ticks.borrow(cs).set(t);
        DRIVER.queue.borrow(cs).borrow_mut().next_expiration(t);
    });
}
