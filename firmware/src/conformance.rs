//! The conformance run (every image but the ECU in the loop's): every golden vector of `replay::VECTORS` through a
//! fresh controller in the slot loop — a timer at each slot's start → read the sensors →
//! `Controller::step` → hand the frame to the radio if the slot has not ended
//! (`ftic_core::ecu::slot_clock`; a late step sends nothing and counts as a deadline miss) — every
//! output compared bit for bit with the host's (with `signed`, the signed runs' vectors too, and
//! after each that altered signatures are rejected); then the memory and cost figures. The exit
//! code says whether all matched.

use crate::io::{Radio, Sensors};
use crate::{board, replay, stack, time_driver, PEERS};
use embassy_time::{Duration, Instant, Timer};
use ftic_core::controller::SlotOutput;
use ftic_core::ecu::conformance::VectorHeader;
use ftic_core::ecu::slot_clock::SlotClock;
use ftic_core::{Controller, Route, SensorFrame};

/// What the slots of a vector are stepped with: its keys in the signed image
/// (`crypto::ReplayAuth`), none in the unsigned one.
#[cfg(feature = "signed")]
type ReplayAuth = crate::crypto::ReplayAuth;
/// What the slots of a vector are stepped with: no keys in the unsigned image.
#[cfg(not(feature = "signed"))]
type ReplayAuth = ftic_core::wire::auth::Unsigned;

/// The authenticator for the vector with header `h`; `None` if it cannot be replayed here (a
/// signed vector in the unsigned image, or keys that are not valid P-256 keys).
fn replay_auth(h: &VectorHeader<'_>) -> Option<ReplayAuth> {
    #[cfg(feature = "signed")]
    return crate::crypto::ReplayAuth::new(h.keys().transpose().ok()?);
    #[cfg(not(feature = "signed"))]
    return h
        .key_bytes
        .is_none()
        .then_some(ftic_core::wire::auth::Unsigned);
}

/// Opens vector `name`: its slots and what it signs and verifies with, and sets `ctrl` to a
/// fresh controller for its car — the one controller of the replay restarted in place
/// ([`Controller::restart`]: no second 2 KB controller on the stack); `None` (logged) if the
/// vector cannot be replayed.
#[inline(never)]
fn open(
    name: &str,
    bytes: &'static [u8],
    ctrl: &mut Option<Controller<PEERS>>,
) -> Option<(replay::VectorIo, ReplayAuth)> {
    let Some((h, io)) = replay::VectorIo::open(bytes) else {
        defmt::error!("{}: bad vector header", name);
        return None;
    };
    let Some(auth) = replay_auth(&h) else {
        defmt::error!("{}: its keys cannot be used in this image", name);
        return None;
    };
    let route = Route::new(h.clane, h.nlane).ok()?;
    let started = match ctrl {
        Some(c) => c.restart(h.uid, route, h.params),
        None => Controller::new(h.uid, route, h.params).map(|c| {
            *ctrl = Some(c);
        }),
    };
    match started {
        Ok(()) => Some((io, auth)),
        Err(e) => {
            defmt::error!("{}: {}", name, e);
            None
        }
    }
}

/// The replay runs the slot ticker fast (20 ms, about seven times the worst step seen under QEMU) so that
/// CI replays hundreds of slots in seconds;
/// on the road the ticker runs at the protocol's `T` (`Paper::slot_s`, 100 ms). A step that
/// ends after its slot sends nothing and counts as a deadline miss, which fails the replay.
const REPLAY_SLOT: Duration = Duration::from_millis(20);

/// One slot of the application: the whole per-slot work of the ECU. The frame goes out only if
/// `in_time()` still holds when it is ready (a frame sent after its slot would be read as the
/// next slot's; `ftic_core::ecu::slot_clock`); the second value is true on such a deadline miss.
fn slot<B: Sensors + Radio>(
    ctrl: &mut Controller<PEERS>,
    slot: u32,
    board: &mut B,
    auth: &mut ReplayAuth,
    in_time: impl FnOnce() -> bool,
) -> Option<(SlotOutput, bool)> {
    let rx = board.received();
    let mut refs: heapless::Vec<&[u8], { ftic_core::ecu::conformance::MAX_RX }> =
        heapless::Vec::new();
    for b in rx.iter() {
        let _ = refs.push(b.as_slice());
    }
    let out = {
        let r = board.read(slot)?;
        let frame = SensorFrame {
            own: r.own,
            front: r.front,
            others: r.others,
        };
        step(ctrl, slot, &frame, &refs, auth)
    };
    let on_time = in_time();
    if let Some(tx) = out.tx_bytes().filter(|_| on_time) {
        board.transmit(&tx);
    }
    Some((out, !on_time))
}

/// The controller's step with the vector's keys (the signed image).
#[cfg(feature = "signed")]
fn step(
    ctrl: &mut Controller<PEERS>,
    slot: u32,
    frame: &SensorFrame<'_>,
    rx: &[&[u8]],
    auth: &mut ReplayAuth,
) -> SlotOutput {
    ctrl.step_with(slot, frame, rx, auth)
}

/// The controller's unsigned step (the unsigned image): `Controller::step`, the call whose cost
/// docs/PERFORMANCE.md gives (the generic `step_with` would be instantiated in this crate, whose
/// `opt-level` is not the core's).
#[cfg(not(feature = "signed"))]
fn step(
    ctrl: &mut Controller<PEERS>,
    slot: u32,
    frame: &SensorFrame<'_>,
    rx: &[&[u8]],
    _: &mut ReplayAuth,
) -> SlotOutput {
    ctrl.step(slot, frame, rx)
}

/// Replays every vector and exits with 0 if all matched in time.
pub async fn run() -> ! {
    defmt::info!(
        "ftic-firmware on {}: replaying {} vectors",
        board::NAME,
        replay::VECTORS.len() + replay::SIGNED_VECTORS.len()
    );
    let start = Instant::now();
    let (mut slots, mut mismatches) = (0u32, 0u32);
    let (mut cost_sum, mut cost_max) = (0u64, 0u64);
    // slot k of the replay starts at epoch + (k − 1)·T: the tick and the slot clock read the same
    // instant (a `Ticker` created a moment before the epoch is read can be a millisecond tick
    // off it, and every step then looks late)
    let epoch = Instant::now() + REPLAY_SLOT;
    let Ok(clock) = SlotClock::new(epoch.as_micros(), REPLAY_SLOT.as_micros()) else {
        semihosting::process::exit(3)
    };
    let (mut k, mut misses) = (0u32, 0u32);
    let mut car: Option<Controller<PEERS>> = None;
    for (name, bytes) in replay::VECTORS.into_iter().chain(replay::SIGNED_VECTORS) {
        let (Some((mut io, mut auth)), Some(ctrl)) = (open(name, bytes, &mut car), car.as_mut())
        else {
            mismatches += 1;
            continue;
        };
        let mut vector_max = 0u64;
        while let Some(t) = io.advance() {
            Timer::at(epoch + REPLAY_SLOT * k).await;
            k = k.saturating_add(1);
            let c0 = time_driver::counts();
            let out = slot(ctrl, t, &mut io, &mut auth, || {
                clock.in_time(k, Instant::now().as_micros())
            });
            let cost = time_driver::counts() - c0;
            cost_sum += cost;
            cost_max = cost_max.max(cost);
            vector_max = vector_max.max(cost);
            if let Some((out, missed)) = out {
                misses += u32::from(missed);
                io.verify(&out);
            }
        }
        #[cfg(feature = "signed")]
        if !auth.rejects_forgeries() {
            defmt::error!("{}: a changed byte or signature verified", name);
            mismatches += 1;
        }
        defmt::info!(
            "{}: {} slots, {} mismatches, dearest step {} SysTick counts",
            name,
            io.slots,
            io.mismatches,
            vector_max
        );
        slots += io.slots;
        mismatches += io.mismatches;
    }
    let elapsed = start.elapsed().as_millis();
    let (hw, size) = stack::high_water(board::RAM_START);
    defmt::info!(
        "summary: slots replayed {}, mismatches {}, deadline misses {}, stack high-water {} of {} bytes, Controller<{}> {} bytes, {} ms",
        slots,
        mismatches,
        misses,
        hw,
        size,
        PEERS,
        core::mem::size_of::<Controller<PEERS>>(),
        elapsed
    );
    let ns_per_count = 1_000_000_000 / u64::from(board::CORE_HZ);
    defmt::info!(
        "step cost over the replay (Controller<{}>): mean {} max {} SysTick counts = {} / {} instructions at -icount shift=0",
        PEERS,
        cost_sum / u64::from(slots.max(1)),
        cost_max,
        cost_sum * ns_per_count / u64::from(slots.max(1)),
        cost_max * ns_per_count
    );
    #[cfg(feature = "cost")]
    crate::synthetic::report(ns_per_count);
    defmt::info!(
        "sizes: Controller<2> {} B, <4> {} B, <8> {} B, <16> {} B, SlotOutput {} B, frame buffer {} B, vector record {} B",
        core::mem::size_of::<Controller<2>>(),
        core::mem::size_of::<Controller<4>>(),
        core::mem::size_of::<Controller<8>>(),
        core::mem::size_of::<Controller<16>>(),
        core::mem::size_of::<SlotOutput>(),
        ftic_core::MAX_FRAME,
        core::mem::size_of::<ftic_core::ecu::conformance::SlotRecord>()
    );
    #[cfg(all(feature = "signed", feature = "cost"))]
    crate::synthetic::report_signed(ns_per_count);
    let ok = mismatches == 0 && misses == 0 && slots > 0;
    semihosting::process::exit(if ok { 0 } else { 1 })
}
