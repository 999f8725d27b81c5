pub mod contact;
pub mod integrate;
pub mod neighbor;
pub mod sim;
pub mod state;
pub mod walls;
