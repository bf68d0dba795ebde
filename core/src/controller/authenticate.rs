//! The authenticate step of receive, with [`crate::rules::Rules::signed_frames`] (`docs/PROTOCOL.md`
//! §14, [`crate::wire::auth`]).
//!
//! A received frame is verified only if acting on it could change this car's state: its
//! `MSGENTER` is not the one the round holds byte for byte (or, outside a round, would mark its
//! lane blind), or its `MSGACK` would count. Anything else in it is inert whoever sent it, so a
//! car verifies a peer's frame once for its `MSGENTER` and once per slot in which its `MSGACK`
//! counts.

use super::output::{Event, SlotOutput};
use crate::alg::enter::EnterRound;
use crate::wire::auth::{verify_frame, AuthError, Authenticator};
use crate::wire::message::{Frame, SIGNATURE_LEN};

/// True if acting on `f` could change this car's state: for `round` (if negotiating), or for
/// the blind-lane check (`unseen`: its `MSGENTER` would mark its lane).
pub(super) fn matters<const N: usize>(
    f: &Frame,
    round: Option<&EnterRound<N>>,
    unseen: bool,
    contents: bool,
) -> bool {
    let Some(r) = round else {
        return unseen;
    };
    let enter = f.enter.as_ref().is_some_and(|e| unseen || !r.holds(e));
    let ack = f.ack.as_ref().is_some_and(|a| r.ack_matters(a, contents));
    enter || ack
}

/// Checks `seal` over `f` ([`verify_frame`]), reporting a failure in `out`.
pub(super) fn verify<A: Authenticator + ?Sized>(
    f: &Frame,
    seal: Option<&[u8; SIGNATURE_LEN]>,
    auth: &mut A,
    out: &mut SlotOutput,
) -> Result<(), AuthError> {
    let r = verify_frame(f, seal, auth);
    if let Err(error) = r {
        out.push(Event::Unauthentic {
            sender: f.sender,
            error,
        });
    }
    r
}
