//! The held-set digest (ours, `docs/PROTOCOL.md` §13): what an `MSGACK` certifies.
//!
//! The paper's `MSGACK = {UID, MSGTYPE}` says only "I hold every competitor's `MSGENTER`". Two
//! cars can then complete a round holding *different* `MSGENTER`s for one lane (a forged or a
//! stale one arrived first at one of them), each rank itself first and both proceed. An `MSGACK`
//! therefore carries the digest of the exact set of `MSGENTER`s its sender holds, its own
//! included; a receiver counts it only if it equals the digest of the set it certified itself
//! ([`crate::alg::enter::EnterRound::on_ack`]). Two cars complete a round only on byte-identical
//! `MSGENTER` sets.
//!
//! The digest is SHA-256 (FIPS 180-4, the `sha2` crate) over an 8-byte domain tag and the held
//! `MSGENTER`s' canonical postcard encodings (self-delimiting) without their junction digest
//! (which they all share with the holder) in the order of their incoming lanes' ids (on the
//! cross `A1..A4`), truncated
//! to 128 bits — one 64-byte SHA-256 block for four `MSGENTER`s of UIDs below 2^21: an
//! insider that could pick two of its own `MSGENTER`s with one digest would need about `2^64`
//! hash evaluations within one round (a birthday search over a set it only learns during the
//! round), which no car can do in 100 ms.

use crate::junction::model::LaneId;
use crate::wire::message::{HeldDigest, HELD_DIGEST_LEN};
use crate::wire::message::{MsgEnter, MsgType};
use serde::Serialize;
use sha2::{Digest, Sha256};

/// Domain separation: a held-set digest can never equal a digest of anything else the project
/// hashes with SHA-256.
const DOMAIN: &[u8; 8] = b"ftic-hs3";

/// What of a held `MSGENTER` the digest covers: every field as on the wire but the junction
/// digest, which every held one shares with the holder (a frame naming another junction is
/// ignored, [`crate::Event::OtherJunction`]): so four `MSGENTER`s still fit one block.
#[derive(Serialize)]
struct Held {
    uid: u32,
    msg_type: MsgType,
    from: LaneId,
    to: LaneId,
    tau_mti: f32,
}

/// The largest postcard encoding of a [`Held`].
const HELD_MAX_ENCODED: usize = 5 + 1 + 1 + 1 + 4;

impl HeldDigest {
    /// The digest of `members`, in any order; at most one per lane counts (the first found),
    /// which is what a round holds.
    pub fn of<'a, I>(members: I) -> HeldDigest
    where
        I: Iterator<Item = &'a MsgEnter> + Clone,
    {
        let mut h = Sha256::new();
        h.update(DOMAIN);
        // by incoming lane id, ascending: the next lane after `last`, its first member
        let mut last: Option<LaneId> = None;
        while let Some(m) = next_lane(members.clone(), last) {
            last = Some(m.from);
            let held = Held {
                uid: m.uid,
                msg_type: m.msg_type,
                from: m.from,
                to: m.to,
                tau_mti: m.tau_mti,
            };
            let mut buf = [0u8; HELD_MAX_ENCODED];
            // the buffer holds the largest one
            let bytes = postcard::to_slice(&held, &mut buf).map_or(&[][..], |b| &*b);
            h.update(bytes);
        }
        let full = h.finalize();
        let mut out = [0u8; HELD_DIGEST_LEN];
        for (o, b) in out.iter_mut().zip(full.iter()) {
            *o = *b;
        }
        HeldDigest(out)
    }
}

/// The first member of the lowest incoming lane id above `last` (any, if `None`).
fn next_lane<'a>(
    members: impl Iterator<Item = &'a MsgEnter>,
    last: Option<LaneId>,
) -> Option<&'a MsgEnter> {
    members
        .filter(|m| last.is_none_or(|l| m.from > l))
        .fold(None, |best: Option<&MsgEnter>, m| match best {
            Some(b) if b.from <= m.from => Some(b),
            _ => Some(m),
        })
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::junction::geometry::Arm;
    use crate::junction::geometry::{Route, Turn};

    fn enter(uid: u32, arm: Arm, tau: f32) -> MsgEnter {
        MsgEnter::new(
            uid,
            crate::junction::cross::ids(Route::with_turn(arm, Turn::Straight)),
            crate::junction::cross::default_digest(),
            tau,
        )
        .unwrap()
    }

    #[test]
    fn order_does_not_matter_contents_do() {
        let a = enter(1, Arm::A1, 3.0);
        let b = enter(2, Arm::A2, 4.0);
        let ab = HeldDigest::of([a, b].iter());
        assert_eq!(ab, HeldDigest::of([b, a].iter()));
        // one bit of one tau changes the digest
        let b2 = enter(2, Arm::A2, f32::from_bits(4.0f32.to_bits() + 1));
        assert_ne!(ab, HeldDigest::of([a, b2].iter()));
        // another UID on the same lane, the same lanes with another member, fewer members
        assert_ne!(ab, HeldDigest::of([a, enter(3, Arm::A2, 4.0)].iter()));
        assert_ne!(ab, HeldDigest::of([a].iter()));
        assert_ne!(HeldDigest::of([a].iter()), HeldDigest::of([].iter()));
    }
}
