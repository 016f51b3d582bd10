//! The learner (paper sec. IV): filled by the learning issue.
#![warn(missing_docs)]
