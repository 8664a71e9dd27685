//! The one error type of orr-sim.

/// Everything that can go wrong when building a scene, a person or a trial.
///
/// Every variant carries the offending value, so that the message alone says what to fix.
#[derive(Debug, Clone, PartialEq, thiserror::Error)]
#[non_exhaustive]
pub enum SimError {
    /// A scalar parameter broke its rule, e.g. `keep_probability must be in [0, 1], got 1.5`.
    #[error("{name} must be {rule}, got {value}")]
    InvalidParameter {
        /// The parameter's name as users write it.
        name: &'static str,
        /// The rule it must satisfy, with its unit.
        rule: &'static str,
        /// The value that was given.
        value: f64,
    },
    /// A target names an object that is not in the scene.
    #[error("object {object_id} is not in the scene")]
    UnknownObject {
        /// The id that was asked for.
        object_id: u32,
    },
    /// Two objects of a scene share an id.
    #[error("object id {object_id} appears twice in the scene")]
    DuplicateObject {
        /// The repeated id.
        object_id: u32,
    },
    /// Random targets need at least two objects to alternate between, a scene needs one to be referred to.
    #[error("the scene has {count} objects, at least {needed} needed")]
    TooFewObjects {
        /// Objects in the scene.
        count: usize,
        /// Objects needed.
        needed: usize,
    },
}
