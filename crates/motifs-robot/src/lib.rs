//! Pioneer 3DX motif backend (paper sec. V).
#![warn(missing_docs)]
