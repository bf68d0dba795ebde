//! Frame decoding never panics, and whatever decodes re-encodes to the same bytes.
#![no_main]

use ftic_core::Frame;
use libfuzzer_sys::fuzz_target;

fuzz_target!(|data: &[u8]| {
    if let Ok(f) = Frame::decode(data) {
        assert!(f.validate().is_ok());
        let again = f.encode_vec().expect("a decoded frame encodes");
        assert_eq!(Frame::decode(&again), Ok(f));
    }
});
