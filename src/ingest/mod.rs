//! Streaming readers for LAS/LAZ clouds and trajectory text files.
