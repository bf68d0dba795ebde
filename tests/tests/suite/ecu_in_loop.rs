//! The ECU in the loop without an emulator (`docs/FIRMWARE.md`): one car of a world driven
//! through the ECU link by `ftic_core::ecu::Ecu` in process (the firmware's own application
//! code), the bytes encoded, framed and checked as on the UART. `firmware/hil.sh` runs the same
//! runs with the firmware under QEMU.

use ftic_core::ecu::link::{CarSetup, EcuRefusal, ECU_LINK_VERSION};
use ftic_core::junction::geometry::Arm;
use ftic_host_sim::air::radio::ChannelConfig;
use ftic_host_sim::ecu::hil::{self, EcuHost, HilOptions};
use ftic_host_sim::ecu::link::{EcuLink, LinkFaults, LoopbackEcu, Pacing};
use ftic_host_sim::error::{HilError, SimError};
use ftic_host_sim::world::ecu_car::EcuPort;
use ftic_host_sim::world::SIM_PEERS;
use ftic_host_sim::{scenario::traffic, Scenario, World};
use std::time::Duration;

fn lockstep() -> Pacing {
    Pacing::Lockstep {
        timeout: Duration::from_millis(50),
    }
}

fn opts(uid: u32, faults: Option<LinkFaults>) -> HilOptions {
    HilOptions {
        uid,
        host: EcuHost::Loopback,
        pacing: lockstep(),
        faults,
    }
}

/// `s` with unsigned frames: the ECU link carries no keys (`docs/FIRMWARE.md`).
fn unsigned(mut s: Scenario) -> Scenario {
    s.params.signed_frames = Some(false);
    s
}

fn json<T: serde::Serialize>(v: &T) -> String {
    serde_json::to_string(v).unwrap()
}

/// The host-only run and the run with `uid` on the ECU: same report, same trace, every slot
/// answered.
fn assert_identical(s: &Scenario, uid: u32) {
    let (want, want_trace) = ftic_host_sim::run(s, true).unwrap();
    let (got, got_trace, hil) = hil::run(s, opts(uid, None), true).unwrap();
    assert_eq!(json(&got), json(&want), "{}", s.name);
    assert_eq!(got_trace.len(), want_trace.len());
    for (a, b) in got_trace.iter().zip(&want_trace) {
        assert_eq!(json(a), json(b), "{} slot {}", s.name, a.slot);
    }
    assert!(hil.stats.slots > 20, "{hil}");
    assert_eq!(hil.stats.lost, 0, "{hil}");
    assert_eq!(hil.ecu.slots, hil.stats.slots);
    assert_eq!((hil.ecu.link_errors, hil.inputs_cut), (0, 0));
}

#[test]
fn the_paper_cases_and_a_lossy_round_run_on_the_ecu_exactly_as_on_the_host() {
    for name in ["fig6b", "fig6c", "fig6d"] {
        assert_identical(&unsigned(Scenario::builtin(name).unwrap()), 2);
    }
    let lossy = unsigned(traffic::random_round(15831));
    assert!(
        matches!(lossy.channel, ChannelConfig::GilbertElliott { .. }),
        "round 15831 is the lossy (Gilbert-Elliott) one"
    );
    assert_identical(&lossy, 32);
}

#[test]
fn a_corrupted_line_loses_slots_that_the_ecu_counts_and_the_car_ends_safe() {
    let mut lost_any = false;
    for seed in [15831, 3, 7, 11] {
        let s = unsigned(traffic::random_round(seed));
        let uid = s.cars[0].uid;
        let (report, _, hil) =
            hil::run(&s, opts(uid, Some(LinkFaults::new(0.15, seed))), false).unwrap();
        assert!(report.is_safe(), "seed {seed}: {report}");
        assert!(hil.stats.faults_injected > 0, "seed {seed}");
        assert!(
            hil.ecu.link_errors + hil.stats.rx_errors > 0,
            "seed {seed}: {hil}"
        );
        // every slot was answered or lost, and a message the ECU dropped lost its slot
        let answered = hil.stats.latencies.len() as u32;
        assert_eq!(answered + hil.stats.lost, hil.stats.slots, "seed {seed}");
        assert!(hil.stats.lost >= hil.ecu.link_errors.min(1), "seed {seed}");
        lost_any |= hil.stats.lost > 0;
    }
    assert!(lost_any);
}

#[test]
fn what_the_link_cannot_carry_is_refused_clearly() {
    let s = unsigned(Scenario::builtin("fig6c").unwrap());
    let link = || {
        EcuLink::new(
            Box::new(LoopbackEcu::<SIM_PEERS>::default()),
            lockstep(),
            None,
        )
    };
    let mut w = World::new(&s, false).unwrap();
    assert!(matches!(
        w.attach_ecu(999, link()),
        Err(HilError::NoSuchCar(999))
    ));
    let mut signed = s.clone();
    signed.params.signed_frames = Some(true);
    let mut w = World::new(&signed, false).unwrap();
    assert!(matches!(
        w.attach_ecu(2, link()),
        Err(HilError::Unsupported(_))
    ));
    let err = hil::run(&signed, opts(2, None), false).err().unwrap();
    assert!(
        matches!(err, SimError::Hil(HilError::Unsupported(_))),
        "{err}"
    );
    // a set-up the ECU refuses fails with the ECU's reason
    let setup = CarSetup {
        version: ECU_LINK_VERSION + 1,
        uid: 2,
        clane: Arm::A1,
        nlane: Arm::A3,
        params: s.params(),
    };
    assert!(matches!(
        link().start(setup),
        Err(HilError::Refused(EcuRefusal::Version(v))) if v == ECU_LINK_VERSION + 1
    ));
}
