//! The ECU application behind the [`crate::ecu::link`]: one car's [`Controller`], driven by the
//! messages of the line, one byte at a time. The firmware feeds it the UART's bytes and sends
//! back what it returns; the host simulator runs the very same code in-process (a loopback ECU)
//! to test the link without an emulator. Like the rest of the core it never reads a clock: the
//! cost of a step is measured with a cycle counter the caller passes in.
//!
//! Nothing on the line can make it panic or guess: a chunk that fails [`crate::ecu::link`]'s
//! checks is counted in [`EcuSummary::link_errors`] and dropped (the car loses that slot, as if
//! its tick had come late, and the vehicle side holds the last command:
//! [`crate::controller::clock::late_accel`]); a set-up it cannot run is refused with a reason.

pub mod conformance;
#[cfg(any(test, feature = "fixtures"))]
pub mod fixture;
pub mod link;
pub mod slot_clock;

use crate::controller::Controller;
use crate::ecu::link::{
    encode, CarSetup, EcuLinkError, EcuRefusal, EcuSummary, FromEcu, MessageRx, SlotInputs,
    SlotReport, ToEcu, ECU_LINK_VERSION, MAX_RX, MAX_TO_ECU_WIRE,
};
use crate::junction::geometry::Route;
use crate::perceive::sensor::SensorFrame;

/// The ECU side of the link, with room for `N` competitors in its controller.
pub struct Ecu<const N: usize> {
    ctrl: Option<Controller<N>>,
    rx: MessageRx<ToEcu, MAX_TO_ECU_WIRE>,
    summary: EcuSummary,
    counter_hz: u32,
    /// Cycle counter when the last message's terminator arrived.
    message_start: u64,
}

impl<const N: usize> Ecu<N> {
    /// An ECU without a car yet, whose cycle counter runs at `counter_hz`.
    pub const fn new(counter_hz: u32) -> Self {
        Ecu {
            ctrl: None,
            rx: MessageRx::new(),
            summary: EcuSummary {
                slots: 0,
                link_errors: 0,
                max_step_cycles: 0,
                total_step_cycles: 0,
                stack_bytes: 0,
                max_message_cycles: 0,
                total_message_cycles: 0,
            },
            counter_hz,
            message_start: 0,
        }
    }

    /// What it has done so far.
    pub fn summary(&self) -> EcuSummary {
        self.summary
    }

    /// Pushes one byte of the line. At the end of a message, runs it and returns the reply to
    /// send; a dropped chunk is counted and answered by nothing. `cycles` reads the cycle
    /// counter (it is called twice around each step).
    pub fn push(&mut self, b: u8, cycles: &mut impl FnMut() -> u64) -> Option<FromEcu> {
        if b == 0 {
            self.message_start = cycles();
        }
        match self.rx.push(b)? {
            Ok(msg) => Some(self.run(msg, cycles)),
            Err(_) => {
                self.summary.link_errors = self.summary.link_errors.saturating_add(1);
                None
            }
        }
    }

    /// Encodes `reply` (the answer [`Ecu::push`] returned) for the line into `buf`; for a slot,
    /// counts the whole message's cost — from its terminator through decoding, the step and
    /// this encoding — in [`EcuSummary::max_message_cycles`].
    pub fn encode(
        &mut self,
        reply: &FromEcu,
        buf: &mut [u8],
        cycles: &mut impl FnMut() -> u64,
    ) -> Result<usize, EcuLinkError> {
        let n = encode(reply, buf)?;
        if !matches!(reply, FromEcu::Slot(_)) {
            return Ok(n);
        }
        let cost = cycles().saturating_sub(self.message_start);
        let s = &mut self.summary;
        s.max_message_cycles = s
            .max_message_cycles
            .max(u32::try_from(cost).unwrap_or(u32::MAX));
        s.total_message_cycles = s.total_message_cycles.saturating_add(cost);
        Ok(n)
    }

    /// Runs one message.
    fn run(&mut self, msg: ToEcu, cycles: &mut impl FnMut() -> u64) -> FromEcu {
        match msg {
            ToEcu::Start(setup) => match self.start(&setup) {
                Ok(()) => FromEcu::Ready {
                    uid: setup.uid,
                    counter_hz: self.counter_hz,
                },
                Err(e) => FromEcu::Refused(e),
            },
            ToEcu::Slot(inputs) => match self.step(&inputs, cycles) {
                Some(report) => FromEcu::Slot(report),
                None => FromEcu::Refused(EcuRefusal::NotStarted),
            },
            ToEcu::Stop => FromEcu::Summary(self.summary),
        }
    }

    /// Builds the controller of `setup`.
    fn start(&mut self, setup: &CarSetup) -> Result<(), EcuRefusal> {
        if setup.version != ECU_LINK_VERSION {
            return Err(EcuRefusal::Version(setup.version));
        }
        if setup.params.rules.signed_frames {
            return Err(EcuRefusal::Signed);
        }
        let route = Route::new(setup.clane, setup.nlane).map_err(|_| EcuRefusal::Route)?;
        match self.ctrl.as_mut() {
            // the one controller restarted in place: no second one on the ECU's stack
            Some(ctrl) => ctrl.restart(setup.uid, route, setup.params),
            None => Controller::new(setup.uid, route, setup.params).map(|c| {
                self.ctrl = Some(c);
            }),
        }
        .map_err(|_| EcuRefusal::Params)
    }

    /// Steps the controller with `inputs`; `None` before a start.
    fn step(
        &mut self,
        inputs: &SlotInputs,
        cycles: &mut impl FnMut() -> u64,
    ) -> Option<SlotReport> {
        let ctrl = self.ctrl.as_mut()?;
        let mut rx: heapless::Vec<&[u8], MAX_RX> = heapless::Vec::new();
        for b in inputs.rx.iter() {
            let _ = rx.push(b.as_slice());
        }
        let frame = SensorFrame {
            own: inputs.own,
            front: inputs.front,
            others: &inputs.others,
        };
        let c0 = cycles();
        let out = ctrl.step(inputs.slot, &frame, &rx);
        let cost = u32::try_from(cycles().saturating_sub(c0)).unwrap_or(u32::MAX);
        let concluded = out
            .decision
            .events
            .iter()
            .any(|e| matches!(e, crate::controller::Event::MainCtrl { .. }));
        let agreement = ctrl.agreement().filter(|_| concluded).cloned();
        let s = &mut self.summary;
        s.slots = s.slots.saturating_add(1);
        s.max_step_cycles = s.max_step_cycles.max(cost);
        s.total_step_cycles = s.total_step_cycles.saturating_add(u64::from(cost));
        let mut report = SlotReport::new(inputs.slot, &out, agreement);
        report.step_cycles = cost;
        report.link_errors = s.link_errors;
        Some(report)
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::ecu::fixture;
    use crate::ecu::link::{encode, MAX_FROM_ECU_WIRE};
    use crate::junction::geometry::{Arm, Turn};
    use crate::params::Params;
    use crate::perceive::sensor::Light;

    fn send(ecu: &mut Ecu<4>, msg: &ToEcu, mangle: impl Fn(&mut [u8])) -> std::vec::Vec<FromEcu> {
        let mut buf = [0u8; MAX_TO_ECU_WIRE];
        let n = encode(msg, &mut buf).unwrap();
        mangle(&mut buf[..n]);
        let mut clock = 0u64;
        let mut cycles = || {
            clock += 5;
            clock
        };
        let replies: std::vec::Vec<_> = buf[..n]
            .iter()
            .filter_map(|&b| ecu.push(b, &mut cycles))
            .collect();
        for r in &replies {
            let mut out = [0u8; MAX_FROM_ECU_WIRE];
            ecu.encode(r, &mut out, &mut cycles).unwrap();
        }
        replies
    }

    fn setup(version: u8, params: Params) -> ToEcu {
        ToEcu::Start(CarSetup {
            version,
            uid: 7,
            clane: Arm::A1,
            nlane: Route::with_turn(Arm::A1, Turn::Left).nlane(),
            params,
        })
    }

    fn inputs(t: u32) -> ToEcu {
        ToEcu::Slot(SlotInputs {
            slot: t,
            own: fixture::own(t),
            front: None,
            others: fixture::others(1, Light::Negotiating).into_iter().collect(),
            rx: heapless::Vec::new(),
        })
    }

    #[test]
    fn it_steps_exactly_like_a_local_controller() {
        let p = Params::unsigned();
        let mut ecu: Ecu<4> = Ecu::new(25_000_000);
        assert_eq!(
            send(&mut ecu, &inputs(1), |_| ()),
            [FromEcu::Refused(EcuRefusal::NotStarted)]
        );
        assert_eq!(
            send(&mut ecu, &setup(7, p), |_| ()),
            [FromEcu::Refused(EcuRefusal::Version(7))]
        );
        let signed = Params {
            rules: crate::Rules {
                signed_frames: true,
                ..p.rules
            },
            ..p
        };
        assert_eq!(
            send(&mut ecu, &setup(ECU_LINK_VERSION, signed), |_| ()),
            [FromEcu::Refused(EcuRefusal::Signed)]
        );
        assert_eq!(
            send(&mut ecu, &setup(ECU_LINK_VERSION, p), |_| ()),
            [FromEcu::Ready {
                uid: 7,
                counter_hz: 25_000_000
            }]
        );
        let route = Route::with_turn(Arm::A1, Turn::Left);
        let mut local: Controller<4> = Controller::new(7, route, p).unwrap();
        let others = fixture::others(1, Light::Negotiating);
        for t in 1..60 {
            let frame = SensorFrame {
                own: fixture::own(t),
                front: None,
                others: &others,
            };
            let want = local.step(t, &frame, &[]);
            let got = send(&mut ecu, &inputs(t), |_| ());
            let [FromEcu::Slot(report)] = got.as_slice() else {
                panic!("slot {t}: {got:?}");
            };
            assert_eq!(report.output().unwrap(), want, "slot {t}");
            assert_eq!(report.step_cycles, 5);
        }
        let s = ecu.summary();
        assert_eq!((s.slots, s.link_errors, s.max_step_cycles), (59, 0, 5));
        // terminator, the step's two reads, the encoding: three counts of 5 apart
        assert_eq!(s.max_message_cycles, 15);
        assert_eq!(send(&mut ecu, &ToEcu::Stop, |_| ()), [FromEcu::Summary(s)]);
    }

    #[test]
    fn a_corrupted_message_is_counted_and_loses_its_slot_only() {
        let mut ecu: Ecu<4> = Ecu::new(1);
        send(
            &mut ecu,
            &setup(ECU_LINK_VERSION, Params::unsigned()),
            |_| (),
        );
        assert!(send(&mut ecu, &inputs(1), |b| b[5] ^= 0x10).is_empty());
        assert!(send(&mut ecu, &inputs(2), |b| b[3] = 0).len() <= 1);
        let got = send(&mut ecu, &inputs(3), |_| ());
        let [FromEcu::Slot(r)] = got.as_slice() else {
            panic!("{got:?}");
        };
        assert_eq!(r.slot, 3);
        assert_eq!(r.link_errors, 3, "one flipped byte, one message cut in two");
        assert_eq!(ecu.summary().slots, 1);
    }

    proptest::proptest! {
        /// Any bytes on the line, before and between valid messages: no panic, every answer
        /// encodes within `MAX_FROM_ECU_WIRE`, and a valid message after a terminator is still
        /// answered.
        #[test]
        fn any_line_input_is_survived(
            noise in proptest::collection::vec(proptest::prelude::any::<u8>(), 0..2000),
            cut in 0usize..2000,
        ) {
            let mut ecu: Ecu<4> = Ecu::new(1);
            let mut clock = 0u64;
            let mut cycles = || { clock += 1; clock };
            let mut start = [0u8; MAX_TO_ECU_WIRE];
            let n = encode(&setup(ECU_LINK_VERSION, Params::unsigned()), &mut start).unwrap();
            let mut slot = [0u8; MAX_TO_ECU_WIRE];
            let k = encode(&inputs(1), &mut slot).unwrap();
            let cut = cut.min(noise.len());
            let line = noise[..cut]
                .iter()
                .chain(&[0])
                .chain(&start[..n])
                .chain(&noise[cut..])
                .chain(&[0])
                .chain(&slot[..k]);
            let mut last = None;
            for &b in line {
                if let Some(reply) = ecu.push(b, &mut cycles) {
                    let mut out = [0u8; MAX_FROM_ECU_WIRE];
                    proptest::prop_assert!(ecu.encode(&reply, &mut out, &mut cycles).is_ok());
                    last = Some(reply);
                }
            }
            let answered = matches!(&last, Some(FromEcu::Slot(r)) if r.slot == 1);
            proptest::prop_assert!(answered, "{:?}", last);
        }
    }
}
