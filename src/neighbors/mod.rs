//! Neighbour search: a cell-linked list built by counting sort (particles reordered by cell),
//! and a brute-force reference used by the tests.
pub mod brute_force;
pub mod cell_list;
pub use cell_list::{CellList, Domain};
