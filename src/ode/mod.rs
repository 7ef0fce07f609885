//! Placeholder: the DOP853 integrator is being written.
