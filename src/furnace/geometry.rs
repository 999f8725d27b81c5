//! The chute trough and other generated furnace meshes.
