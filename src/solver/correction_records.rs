//! The records the corrected fast passes read for the Bonet & Lok (1999) gradient correction
//! (`physics::gradient_correction_bonet_lok1999`), shared by water's and soil's force passes:
//! each particle's position and volume, its matrix `L_i` summed from them, and the matrix again
//! as the packed `PairCorrection` a pass reads for a neighbour.

use crate::kernels::Kernel;
use crate::math::Mat3;
use crate::neighbors::VerletLists;
use crate::parallel::par_map;
use crate::particles::{Kind, Particles};
use crate::physics::gradient_correction_bonet_lok1999::{PairCorrection, VolumeIn};
use crate::physics::pair_passes::PairPasses;

#[derive(Default)]
pub(super) struct CorrectionRecords {
    volumes: Vec<VolumeIn>,
    pairs: Vec<PairCorrection>,
}

impl CorrectionRecords {
    /// The matrix of every non-wall particle of `p` into `matrices` (a wall's is the identity,
    /// never read), by `form`, and the pairs' records from them.
    pub fn update(
        &mut self,
        form: PairPasses,
        kernel: &Kernel,
        lists: &VerletLists,
        p: &Particles,
        matrices: &mut Vec<Mat3>,
    ) {
        let (pos, mass, rho, kind) = (&p.pos, &p.mass, &p.rho, &p.kind);
        self.volumes.resize(p.len(), VolumeIn::default());
        par_map(&mut self.volumes, |i| VolumeIn {
            pos: pos[i],
            volume: mass[i] / rho[i],
        });
        let volumes = &self.volumes;
        matrices.resize(p.len(), Mat3::identity());
        par_map(matrices, |i| {
            if kind[i] == Kind::Wall {
                Mat3::identity()
            } else {
                form.correction_matrix(kernel, volumes, lists, i)
            }
        });
        self.pairs.resize(p.len(), PairCorrection::default());
        par_map(&mut self.pairs, |i| {
            PairCorrection::new(&matrices[i], kind[i] == Kind::Wall)
        });
    }

    /// Each particle's record for the pairs, of the last `update`.
    pub fn pairs(&self) -> &[PairCorrection] {
        &self.pairs
    }
}
