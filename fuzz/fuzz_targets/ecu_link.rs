//! The ECU application (`ftic_core::ecu::Ecu`) on arbitrary bytes of its serial line, with a
//! valid set-up first: never panics, every answer encodes within `MAX_FROM_ECU_WIRE`, and the
//! link-error count never decreases.
#![no_main]

use ftic_core::ecu::link::{
    encode, CarSetup, ToEcu, ECU_LINK_VERSION, MAX_FROM_ECU_WIRE, MAX_TO_ECU_WIRE,
};
use ftic_core::ecu::Ecu;
use ftic_core::{Arm, Params};
use libfuzzer_sys::fuzz_target;

fuzz_target!(|line: &[u8]| {
    let mut ecu: Ecu<4> = Ecu::new(1);
    let mut clock = 0u64;
    let mut cycles = || {
        clock += 1;
        clock
    };
    let setup = ToEcu::Start(CarSetup {
        version: ECU_LINK_VERSION,
        uid: 1,
        clane: Arm::A1,
        nlane: Arm::A3,
        params: Params::unsigned(),
    });
    let mut start = [0u8; MAX_TO_ECU_WIRE];
    let n = encode(&setup, &mut start).expect("the set-up fits");
    let mut errors = 0;
    for &b in start[..n].iter().chain(line) {
        if let Some(reply) = ecu.push(b, &mut cycles) {
            let mut out = [0u8; MAX_FROM_ECU_WIRE];
            assert!(ecu.encode(&reply, &mut out, &mut cycles).is_ok());
        }
        assert!(ecu.summary().link_errors >= errors);
        errors = ecu.summary().link_errors;
    }
});
