//! What a car senses of itself and of the other cars: noisy sensors, two fused channels, and the
//! faults that wrap a car's sensors (a faulty sensor is [`sensor_faults::CarSensors`] around the
//! true reading).

pub mod sensor_faults;
pub mod sensor_fusion;
pub mod sensors;
