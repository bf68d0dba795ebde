//! Keys for signed frames: the trust anchor and certificates, the revocation list, and the keys
//! of a whole run.

pub mod keys;
pub mod pki;
pub mod revocation;
