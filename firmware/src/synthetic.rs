//! Synthetic per-step costs for 2 and 8 competitor capacity, on the fixtures of
//! `ftic_core::fixture` that the host's criterion benchmarks measure too: an SD step, the step
//! in which all `MSGENTER`s arrive (ENTER), the step in which all `MSGACK`s arrive (ACK →
//! MAINCTRL), and a step of the EXIT wait.

use crate::time_driver;
use ftic_core::fixture::{self, Stage};

/// Time counts of the measured step of `stage` at capacity `N` (0 if the fixture cannot be built).
fn measure<const N: usize>(stage: Stage) -> u64 {
    let Some(p) = fixture::prepare::<N>(stage) else {
        return 0;
    };
    let mut c = p.controller.clone();
    let t0 = time_driver::counts();
    let _ = p.step(&mut c);
    time_driver::counts() - t0
}

/// Logs the costs in instructions (valid under `-icount shift=0`).
pub fn report(ns_per_count: u64) {
    for stage in [Stage::Sd, Stage::Enter, Stage::Ack, Stage::Exit] {
        defmt::info!(
            "step {} cost: 2 peers {} instructions, 8 peers {} instructions (±{} at -icount shift=0)",
            stage.name(),
            measure::<2>(stage) * ns_per_count,
            measure::<8>(stage) * ns_per_count,
            ns_per_count
        );
    }
}

/// Signed steps with 3 peers on `Controller<4>` (features `cost` + `signed`): the step in which
/// the 3 peers' signed `MSGENTER`s arrive (3 verifies, 1 sign) and the step in which their
/// signed `MSGACK`s arrive and MAINCTRL runs (3 verifies, 1 sign), and one sign and one verify
/// alone. The peers' frames are signed beforehand with their own keys (not measured).
#[cfg(feature = "signed")]
pub fn report_signed(ns_per_count: u64) {
    use crate::crypto::McuAuth;
    use ftic_core::auth::{frame_tbs, Authenticator};
    use ftic_core::fixture::{ack_frame, arm, enter_frame, others, own, Bytes};
    use ftic_core::geometry::Turn;
    use ftic_core::{Arm, ArmSet, Controller, Frame, Light, Params, Route, SensorFrame};
    const PEERS: usize = 3;
    let key = |n: u8| {
        let mut s = [0x11u8; 32];
        s[31] = n;
        McuAuth::<PEERS>::new(s)
    };
    let (Some(mut me), Some(mut peers)) = (
        key(1),
        (0..PEERS as u8).try_fold(heapless::Vec::<McuAuth<PEERS>, PEERS>::new(), |mut v, k| {
            v.push(key(2 + k)?).ok()?;
            Some(v)
        }),
    ) else {
        defmt::error!("signed cost: key setup failed");
        return;
    };
    for (k, p) in peers.iter().enumerate() {
        me.admit(10 + k as u32, p.public());
    }
    let seal = |b: Bytes, a: &mut McuAuth<PEERS>| -> Bytes {
        let Ok(f) = Frame::decode(&b) else { return b };
        let Ok(sig) = a.sign(frame_tbs(&f).as_bytes()) else {
            return b;
        };
        f.with_seal(Some(sig)).encode_vec().unwrap_or(b)
    };
    let params = Params {
        signed_frames: true,
        ..Params::default()
    };
    let Ok(mut c) = Controller::<4>::new(1, Route::with_turn(Arm::A1, Turn::Straight), params)
    else {
        return;
    };
    let d = others(PEERS, Light::Negotiating);
    let step = |c: &mut Controller<4>, slot: u32, rx: &[Bytes], me: &mut McuAuth<PEERS>| {
        let refs: heapless::Vec<&[u8], 8> = rx.iter().map(|b| b.as_slice()).collect();
        let frame = SensorFrame {
            own: own(slot),
            front: None,
            others: &d,
        };
        let t0 = time_driver::counts();
        let out = c.step_with(slot, &frame, &refs, me);
        (time_driver::counts() - t0, out)
    };
    step(&mut c, 1, &[], &mut me);
    let enters: heapless::Vec<Bytes, PEERS> = (0..PEERS)
        .map(|k| seal(enter_frame(k, 20.0 + k as f32, 1), &mut peers[k]))
        .collect();
    let (enter_cost, _) = step(&mut c, 2, &enters, &mut me);
    let held = (0..PEERS).fold(ArmSet::single(Arm::A1), |s, k| s.with(arm(k)));
    let digest = c.round().map(|r| r.held_digest()).unwrap_or_default();
    let acks: heapless::Vec<Bytes, PEERS> = (0..PEERS)
        .map(|k| seal(ack_frame(k, held, digest, 2), &mut peers[k]))
        .collect();
    let (ack_cost, out) = step(&mut c, 3, &acks, &mut me);
    let completed = out
        .events
        .iter()
        .any(|e| matches!(e, ftic_core::Event::MainCtrl { .. }));
    let t0 = time_driver::counts();
    let sig = me.sign(b"one frame");
    let sign_cost = time_driver::counts() - t0;
    // a verifier that knows this car's key
    let Some(mut other) = key(9) else { return };
    other.admit(1, me.public());
    let t0 = time_driver::counts();
    let ok = sig.map(|s| other.verify(1, b"one frame", &s).is_ok()) == Ok(true);
    let verify_cost = time_driver::counts() - t0;
    defmt::info!(
        "signed step cost, 3 peers: ENTER {} instructions, ACK (MAINCTRL {}) {} instructions; one sign {}, one verify {} ({})",
        enter_cost * ns_per_count,
        completed,
        ack_cost * ns_per_count,
        sign_cost * ns_per_count,
        verify_cost * ns_per_count,
        ok
    );
}
