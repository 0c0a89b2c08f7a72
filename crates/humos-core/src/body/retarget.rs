//! Retargeting (in progress).
