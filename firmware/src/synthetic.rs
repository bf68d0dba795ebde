//! Synthetic per-step costs for 2 and 8 competitor capacity, on the fixtures of
//! `ftic_core::ecu::fixture` that the host's criterion benchmarks measure too: an SD step, the step
//! in which all `MSGENTER`s arrive (ENTER), the step in which all `MSGACK`s arrive (ACK →
//! MAINCTRL), and a step of the EXIT wait.

use crate::time_driver;
use ftic_core::ecu::fixture::{self, Stage};
use ftic_core::junction::model::{Junction, MovementId};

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

/// Time counts of the measured step of `stage` at capacity `N` on movement `own` of junction
/// `j` (0 if the fixture cannot be built).
fn measure_on<const N: usize>(j: &Junction, own: MovementId, stage: Stage) -> u64 {
    let Some(p) = fixture::prepare_on_junction::<N>(j, own, stage) else {
        return 0;
    };
    let mut c = p.controller.clone();
    let t0 = time_driver::counts();
    let _ = p.step(&mut c);
    time_driver::counts() - t0
}

/// The own movement of the `step on five` fixture (as the host's criterion group picks it): the
/// first whose EXIT stage waits, its competitors' movements conflicting with it.
fn own_on(j: &Junction) -> Option<MovementId> {
    j.movement_ids().find(|&m| {
        fixture::prepare_on_junction::<4>(j, m, Stage::Exit)
            .is_some_and(|p| p.controller.phase() == ftic_core::Phase::Yield)
    })
}

/// Logs the costs in instructions (valid under `-icount shift=0`): on the paper's cross, then on
/// the largest junction of the set (`five`, built on the MCU from `five.rs`).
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
    let Some(j) = crate::five::build() else {
        defmt::error!("the junction five does not build");
        return;
    };
    let Some(own) = own_on(&j) else {
        defmt::error!("no movement of five waits in the EXIT fixture");
        return;
    };
    for stage in [Stage::Sd, Stage::Enter, Stage::Ack, Stage::Exit] {
        defmt::info!(
            "step on five {} cost: 2 peers {} instructions, 8 peers {} instructions (±{} at -icount shift=0)",
            stage.name(),
            measure_on::<2>(&j, own, stage) * ns_per_count,
            measure_on::<8>(&j, own, stage) * ns_per_count,
            ns_per_count
        );
    }
}

/// The signed-cost fixtures: this car's keys (trusting the peers') and the three peers' keys.
#[cfg(feature = "signed")]
type SignedKeys = (
    crate::crypto::McuAuth<3>,
    heapless::Vec<crate::crypto::McuAuth<3>, 3>,
);

/// A fixed test key `n` (not secret: a measurement fixture).
#[cfg(feature = "signed")]
fn test_key(n: u8) -> Option<crate::crypto::McuAuth<3>> {
    let mut s = [0x11u8; 32];
    s[31] = n;
    crate::crypto::McuAuth::new(s)
}

/// Car 1's keys, trusting the fixture peers `10..13`, and the peers' keys.
#[cfg(feature = "signed")]
fn signed_keys() -> Option<SignedKeys> {
    let mut me = test_key(1)?;
    let mut peers = heapless::Vec::new();
    for k in 0..3u8 {
        let p = test_key(2 + k)?;
        me.admit(10 + u32::from(k), p.public());
        peers.push(p).ok()?;
    }
    Some((me, peers))
}

/// `bytes` (an unsigned fixture frame) sealed by `auth` ([`ftic_core::wire::auth::sign_frame`]).
#[cfg(feature = "signed")]
fn sealed(
    bytes: ftic_core::ecu::fixture::Bytes,
    auth: &mut crate::crypto::McuAuth<3>,
) -> ftic_core::ecu::fixture::Bytes {
    let Ok(f) = ftic_core::Frame::decode(&bytes) else {
        return bytes;
    };
    let Ok(sig) = ftic_core::wire::auth::sign_frame(&f, auth) else {
        return bytes;
    };
    f.with_seal(Some(sig)).encode_vec().unwrap_or(bytes)
}

/// Time counts of the signed ENTER step (3 peers' `MSGENTER`s arrive: 3 verifies, 1 sign) and
/// of the signed ACK step (their `MSGACK`s arrive, MAINCTRL: 3 verifies, 1 sign) of
/// `Controller<4>`, and whether MAINCTRL ran.
#[cfg(feature = "signed")]
fn signed_steps(keys: &mut SignedKeys) -> Option<(u64, u64, bool)> {
    use ftic_core::ecu::fixture::{ack_frame, arm, enter_frame, others, own, Bytes};
    use ftic_core::junction::cross::{in_lane, lanes_of};
    use ftic_core::junction::geometry::Turn;
    use ftic_core::{Arm, Controller, Light, Params, Route, SensorFrame};
    let (me, peers) = keys;
    let params = Params {
        rules: ftic_core::Rules {
            signed_frames: true,
            ..ftic_core::Rules::DEFAULT
        },
        ..Params::default()
    };
    let mut c = Controller::<4>::new(1, Route::with_turn(Arm::A1, Turn::Straight), params).ok()?;
    let d = others(3, Light::Negotiating);
    let mut step = |c: &mut Controller<4>, slot: u32, rx: &[Bytes]| {
        let refs: heapless::Vec<&[u8], 8> = rx.iter().map(|b| b.as_slice()).collect();
        let frame = SensorFrame {
            own: own(slot),
            front: None,
            others: &d,
        };
        let t0 = time_driver::counts();
        let out = c.step_with(slot, &frame, &refs, &mut *me);
        (time_driver::counts() - t0, out)
    };
    step(&mut c, 1, &[]);
    let enters: heapless::Vec<Bytes, 3> = peers
        .iter_mut()
        .enumerate()
        .map(|(k, p)| sealed(enter_frame(k, 20.0 + k as f32, 1), p))
        .collect();
    let (enter_cost, _) = step(&mut c, 2, &enters);
    let held = (0..3).fold(lanes_of(&[Arm::A1]), |s, k| s.with(in_lane(arm(k))));
    let digest = c.round().map(|r| r.held_digest()).unwrap_or_default();
    let acks: heapless::Vec<Bytes, 3> = peers
        .iter_mut()
        .enumerate()
        .map(|(k, p)| sealed(ack_frame(k, held, digest, 2), p))
        .collect();
    let (ack_cost, out) = step(&mut c, 3, &acks);
    let completed = out
        .decision
        .events
        .iter()
        .any(|e| matches!(e, ftic_core::Event::MainCtrl { .. }));
    Some((enter_cost, ack_cost, completed))
}

/// Signed steps with 3 peers (features `cost` + `signed`, [`signed_steps`]) and one signature
/// and one verification alone. The peers' frames are signed beforehand (not measured).
#[cfg(feature = "signed")]
pub fn report_signed(ns_per_count: u64) {
    use ftic_core::wire::auth::Authenticator;
    let Some(mut keys) = signed_keys() else {
        defmt::error!("signed cost: key setup failed");
        return;
    };
    let Some((enter_cost, ack_cost, completed)) = signed_steps(&mut keys) else {
        return;
    };
    let (me, peers) = &mut keys;
    let t0 = time_driver::counts();
    let sig = me.sign(b"one frame");
    let sign_cost = time_driver::counts() - t0;
    // a verifier that knows this car's key
    let Some(other) = peers.first_mut() else {
        return;
    };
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
