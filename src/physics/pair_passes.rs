//! The choice between the scalar and the AVX2 form of the pair passes, made once per run.

use super::fluid_rates::{
    water_acceleration, water_continuity, ContinuityIn, MomentumIn, WaterPass,
};
use super::gradient_correction_bonet_lok1999::{
    correction_matrix, CorrectedPairs, PairCorrection, VolumeIn,
};
use super::soil::rates_packed::{
    soil_acceleration_packed, soil_continuity_packed, SoilContinuityIn, SoilMomentumIn, SoilPass,
};
use crate::kernels::Kernel;
use crate::math::{Mat3, Real, Vec3};
use crate::neighbors::VerletLists;

/// Which implementation the pair passes run: the scalar functions of `fluid_rates` and
/// `soil::rates_packed`, or their AVX2 forms (`fluid_rates_avx2`, `soil::rates_avx2`), which only [`PairPasses::detect`] turns on, on a CPU that has AVX2 —
/// so that the `unsafe` calls rest on one check, made here.
#[derive(Clone, Copy, Debug, Default)]
pub struct PairPasses {
    avx2: bool,
}

impl PairPasses {
    /// AVX2 where the CPU has it and the kernel is the cubic spline (the AVX2 passes' kernel).
    pub fn detect(kernel: &Kernel) -> Self {
        #[cfg(target_arch = "x86_64")]
        let avx2 = std::arch::is_x86_feature_detected!("avx2") && kernel.cubic().is_some();
        #[cfg(not(target_arch = "x86_64"))]
        let avx2 = {
            let _ = kernel;
            false
        };
        Self { avx2 }
    }

    /// Which form the continuity and force passes run (`"avx2"` or `"scalar"`), for the run's
    /// summary.
    pub fn name(&self) -> &'static str {
        if self.avx2 {
            "avx2"
        } else {
            "scalar"
        }
    }

    /// [`water_continuity`] of particle `i`.
    #[inline]
    pub fn continuity(
        &self,
        v: &WaterPass,
        rec: &[ContinuityIn],
        lists: &VerletLists,
        i: usize,
    ) -> Real {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: `avx2` is set only on a CPU with AVX2 (`detect`); the lists index
            // particles of `rec`.
            return unsafe { super::fluid_rates_avx2::water_continuity(v, rec, lists, i) };
        }
        water_continuity(v, rec, lists, i)
    }

    /// [`water_acceleration`] of particle `i`. With the gradient correction on every pair
    /// (`v.correction` is `CorrectedPairs::All`), `corrected` holds every particle's record
    /// of the same matrices, which the AVX2 form reads.
    #[inline]
    pub fn acceleration(
        &self,
        v: &WaterPass,
        rec: &[MomentumIn],
        corrected: Option<&[PairCorrection]>,
        lists: &VerletLists,
        i: usize,
    ) -> (Vec3, u32) {
        assert!(corrected.is_none_or(|l| l.len() == rec.len()));
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            debug_assert_eq!(
                corrected.is_some(),
                matches!(v.correction, CorrectedPairs::All(_))
            );
            // SAFETY: as in `continuity`; `corrected` is as long as `rec`.
            return unsafe {
                super::fluid_rates_avx2::water_acceleration(v, rec, corrected, lists, i)
            };
        }
        water_acceleration(v, rec, lists, i)
    }

    /// Whether the pair-once forms of the passes run (`fluid_rates_once_avx2`,
    /// `soil::rates_once_avx2`; AVX2 only: without it the two-sided passes run).
    pub fn pair_once(&self) -> bool {
        self.avx2
    }

    /// `fluid_rates_once_avx2::water_acceleration` of particle `i` over its `half` lists.
    ///
    /// # Safety
    /// [`PairPasses::pair_once`] must hold, and no other thread may touch the rows of
    /// `partner` that `i`'s owned pairs name meanwhile.
    #[cfg(target_arch = "x86_64")]
    #[inline]
    pub unsafe fn acceleration_once(
        &self,
        v: &WaterPass,
        rec: &[MomentumIn],
        lists: &VerletLists,
        half: (&[u32], &[u32]),
        i: usize,
        partner: *mut [Real; 4],
    ) -> (Vec3, u32) {
        debug_assert!(self.avx2 && v.correction.is_none());
        unsafe { super::fluid_rates_once_avx2::water_acceleration(v, rec, lists, half, i, partner) }
    }

    /// `fluid_rates_once_avx2::water_continuity` of particle `i` over its `half` lists.
    ///
    /// # Safety
    /// As [`PairPasses::acceleration_once`].
    #[cfg(target_arch = "x86_64")]
    #[inline]
    pub unsafe fn continuity_once(
        &self,
        v: &WaterPass,
        rec: &[ContinuityIn],
        lists: &VerletLists,
        half: (&[u32], &[u32]),
        i: usize,
        partner: *mut Real,
    ) -> Real {
        debug_assert!(self.avx2);
        unsafe { super::fluid_rates_once_avx2::water_continuity(v, rec, lists, half, i, partner) }
    }

    /// `soil::rates_once_avx2::soil_acceleration` of particle `i` over its `half` lists.
    ///
    /// # Safety
    /// As [`PairPasses::acceleration_once`].
    #[cfg(target_arch = "x86_64")]
    #[inline]
    pub unsafe fn soil_acceleration_once(
        &self,
        v: &SoilPass,
        rec: &[SoilMomentumIn],
        lists: &VerletLists,
        half: (&[u32], &[u32]),
        i: usize,
        partner: *mut [Real; 4],
    ) -> (Vec3, u32) {
        debug_assert!(self.avx2);
        unsafe { super::soil::rates_once_avx2::soil_acceleration(v, rec, lists, half, i, partner) }
    }

    /// [`soil_continuity_packed`] of particle `i`.
    #[inline]
    pub fn soil_continuity(
        &self,
        v: &SoilPass,
        rec: &[SoilContinuityIn],
        lists: &VerletLists,
        i: usize,
    ) -> (Real, Mat3) {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: as in `continuity`.
            return unsafe { super::soil::rates_avx2::soil_continuity(v, rec, lists, i) };
        }
        soil_continuity_packed(v, rec, lists, i)
    }

    /// [`soil_acceleration_packed`] of particle `i`, with the gradient correction on every
    /// pair if `corrected` holds every particle's record.
    #[inline]
    pub fn soil_acceleration(
        &self,
        v: &SoilPass,
        rec: &[SoilMomentumIn],
        corrected: Option<&[PairCorrection]>,
        lists: &VerletLists,
        i: usize,
    ) -> (Vec3, u32) {
        assert!(corrected.is_none_or(|l| l.len() == rec.len()));
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: as in `continuity`; `corrected` is as long as `rec`.
            return unsafe {
                super::soil::rates_avx2::soil_acceleration(v, rec, corrected, lists, i)
            };
        }
        soil_acceleration_packed(v, rec, corrected, lists, i)
    }

    /// The Bonet & Lok matrix `L_i` of particle `i` ([`correction_matrix`]) from the records'
    /// positions and volumes.
    #[inline]
    pub fn correction_matrix(
        &self,
        kernel: &Kernel,
        rec: &[VolumeIn],
        lists: &VerletLists,
        i: usize,
    ) -> Mat3 {
        #[cfg(target_arch = "x86_64")]
        if self.avx2 {
            // SAFETY: as in `continuity` (`avx2` implies the cubic spline).
            return unsafe {
                super::gradient_correction_avx2::correction_matrix(kernel, rec, lists, i)
            };
        }
        correction_matrix(kernel, rec, |j| rec[j].volume, lists, i)
    }
}
