//! Voxelisation of the cloud and the trajectory while streaming (thesis §2.2.1).
