//! What a car knows of the other cars from its sensors: the SD inputs of a slot ([`sensor`]),
//! which track is which round member ([`tracks`]), tracks remembered across slots
//! ([`track_memory`]) and which a full list keeps ([`arm_order`]), the cross-checks of sensors
//! against V2V ([`crosscheck`]), and what a sensed indicator says ([`indicator`]). Imports the
//! junction and the wire.

pub mod arm_order;
pub mod crosscheck;
pub mod indicator;
pub mod sensor;
pub mod track_memory;
pub mod tracks;
