//! The air between the cars: the radio channel models, and the adversary that wraps a channel
//! (it hears every frame and injects forgeries into what the channel delivers).

pub mod adversary;
pub mod radio;
