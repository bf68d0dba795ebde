//! The junctions that scenarios name, loaded once per process ([`super::Scenario::map`]): a
//! sweep builds thousands of worlds on one junction, and reading a SUMO network and deriving its
//! zones each time would cost more than the runs.

use crate::junction::{self, Map};
use std::collections::HashMap;
use std::sync::{Arc, Mutex, OnceLock};

/// A junction by its name or path; the paper's cross by its lane width too.
type Key = (String, u32);

fn cache() -> &'static Mutex<HashMap<Key, Arc<Map>>> {
    static CACHE: OnceLock<Mutex<HashMap<Key, Arc<Map>>>> = OnceLock::new();
    CACHE.get_or_init(|| Mutex::new(HashMap::new()))
}

/// The junction `spec` ([`junction::load`]); `cross` with lanes `lane_width_m` wide.
pub fn load(spec: &str, lane_width_m: f32) -> Result<Arc<Map>, crate::error::SimError> {
    let cross = spec == "cross";
    let key = (
        spec.to_string(),
        if cross { lane_width_m.to_bits() } else { 0 },
    );
    if let Some(map) = cache().lock().ok().and_then(|c| c.get(&key).cloned()) {
        return Ok(map);
    }
    let map = Arc::new(if cross {
        Map::four_arm_cross(lane_width_m).map_err(|source| {
            crate::error::SimError::JunctionFile {
                path: spec.into(),
                source,
            }
        })?
    } else {
        junction::load(spec, None)?
    });
    if let Ok(mut c) = cache().lock() {
        c.insert(key, Arc::clone(&map));
    }
    Ok(map)
}
