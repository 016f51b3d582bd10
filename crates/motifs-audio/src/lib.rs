//! Audio motif backend.
#![warn(missing_docs)]
