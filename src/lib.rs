pub mod contact;
pub mod integrate;
pub mod neighbor;
pub mod output;
pub mod sim;
pub mod state;
pub mod walls;
