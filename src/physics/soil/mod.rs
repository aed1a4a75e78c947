//! Elastic-perfectly-plastic soil after Bui, Fukagawa, Sako, Ohno (2008).
pub mod artificial_stress_monaghan2000;
pub mod drucker_prager_bui2008;
pub mod interface_stress_mls;
pub mod rates;
#[cfg(target_arch = "x86_64")]
pub mod rates_avx2;
#[cfg(target_arch = "x86_64")]
pub mod rates_once_avx2;
pub mod rates_packed;
pub mod wall_friction_coulomb;
