//! The transmit stage of a slot: the round's `MSGENTER`/`MSGACK` (Alg. 2a), or, for `F + 1`
//! slots after MAINCTRL, the ACK linger (ours, `docs/PROTOCOL.md` §2.2), which runs beside the
//! phases as its own small machine; sealed with the car's signature when frames are signed
//! ([`crate::wire::auth::sign_frame`]).

use super::output::{Event, SlotOutput};
use super::state::State;
use super::Controller;
use crate::wire::auth::{sign_frame, Authenticator};
use crate::wire::message::{Frame, MsgAck, MsgEnter, ValidFrame};

/// The ACK linger: after MAINCTRL a car keeps confirming the agreed set, so that a peer that
/// lost the last `MSGACK` still completes the round instead of falling back.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Linger {
    /// Nothing to confirm.
    Idle,
    /// Send `ack` in every slot up to and including `until` while proceeding, yielding or
    /// crossing.
    Confirming {
        /// The `MSGACK` of the completed round.
        ack: MsgAck,
        /// Last slot to send it in.
        until: u32,
    },
}

impl Linger {
    /// Feeds the linger into `h` ([`crate::wire::digest`]).
    pub fn write_digest<H: core::hash::Hasher>(&self, h: &mut H) {
        match self {
            Linger::Idle => h.write_u8(0),
            Linger::Confirming { ack, until } => {
                h.write_u8(1);
                ack.write_digest(h);
                h.write_u32(*until);
            }
        }
    }
}

impl<const N: usize> Controller<N> {
    /// Transmit: what this slot broadcasts, validated (an invalid frame is an `Encode` event
    /// and is not sent).
    pub(super) fn transmit<A: Authenticator + ?Sized>(
        &mut self,
        slot: u32,
        auth: &mut A,
        out: &mut SlotOutput,
    ) {
        let msgs: Option<(Option<MsgEnter>, Option<MsgAck>)> = match &mut self.state {
            State::Negotiating(r) => Some(r.transmit()),
            State::Proceed(_) | State::Yield(_) | State::Crossing(_) => match self.linger {
                Linger::Confirming { ack, until } if slot <= until => Some((None, Some(ack))),
                _ => None,
            },
            _ => None,
        };
        let Some((enter, ack)) = msgs else {
            // not negotiating (a round always sends), and nothing left to confirm
            self.linger = Linger::Idle;
            return;
        };
        let frame = match ValidFrame::new(Frame::new(self.uid, slot, enter, ack)) {
            Ok(f) => f,
            Err(e) => {
                out.push(Event::Encode(e));
                return;
            }
        };
        if !self.params.rules.signed_frames {
            out.tx = Some(frame);
            return;
        }
        match sign_frame(&frame, auth) {
            Ok(sig) => {
                out.tx = Some(frame);
                out.seal = Some(sig);
            }
            Err(e) => out.push(Event::SignFailed(e)),
        }
    }
}
