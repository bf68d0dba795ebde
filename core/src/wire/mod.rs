//! What goes on the air and how it is checked: the frames and their messages (Sec. III-B,
//! [`message`]), the protocol-state digests ([`digest`]), the held-set digest an `MSGACK`
//! certifies ([`held_digest`]), signed frames ([`auth`]) and the serial framing of a radio modem
//! ([`link`]). Imports only the junction below it.

pub mod auth;
pub mod digest;
pub mod held_digest;
pub mod link;
pub mod message;
