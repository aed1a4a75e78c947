//! Checks of a parsed scenario that serde cannot express: signs, ranges, references between
//! sections, geometry. Each failure is one line naming the key and its value.

#![allow(clippy::needless_range_loop)] // axis loops index several arrays at once

use super::schema::*;

fn positive(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v > 0.0 {
        Ok(())
    } else {
        Err(format!("key `{key}` = {v}: must be a positive number"))
    }
}

fn non_negative(key: &str, v: f64) -> Result<(), String> {
    if v.is_finite() && v >= 0.0 {
        Ok(())
    } else {
        Err(format!("key `{key}` = {v}: must be zero or positive"))
    }
}

fn finite3(key: &str, v: &[f64; 3]) -> Result<(), String> {
    if v.iter().all(|x| x.is_finite()) {
        Ok(())
    } else {
        Err(format!("key `{key}` = {v:?}: must be finite"))
    }
}

fn ordered_box(key: &str, min: &[f64; 3], max: &[f64; 3]) -> Result<(), String> {
    finite3(&format!("{key}.min"), min)?;
    finite3(&format!("{key}.max"), max)?;
    for a in 0..3 {
        if max[a] <= min[a] {
            return Err(format!(
                "key `{key}.max` = {max:?}: must exceed `{key}.min` = {min:?} on every axis"
            ));
        }
    }
    Ok(())
}

const AXES: [&str; 3] = ["x", "y", "z"];

use crate::neighbors::cell_list::MAX_CELLS;

impl Scenario {
    /// Every check; the first failure is returned.
    pub fn validate(&self) -> Result<(), String> {
        if self.dimension != 2 && self.dimension != 3 {
            return Err(format!(
                "key `dimension` = {}: must be 2 (a plane scene) or 3",
                self.dimension
            ));
        }
        let n = &self.numerics;
        positive("numerics.spacing", n.spacing)?;
        positive("numerics.h_factor", n.h_factor)?;
        if n.h_factor > 3.0 {
            return Err(format!(
                "key `numerics.h_factor` = {}: must be at most 3",
                n.h_factor
            ));
        }
        positive("numerics.cfl", n.cfl)?;
        if n.cfl > 1.0 {
            return Err(format!("key `numerics.cfl` = {}: must be at most 1", n.cfl));
        }
        positive("numerics.end_time", n.end_time)?;
        positive("numerics.output_interval", n.output_interval)?;
        non_negative("numerics.snapshot_interval", n.snapshot_interval)?;
        non_negative("numerics.relaxation_time", n.relaxation_time)?;
        non_negative("numerics.checkpoint_minutes", n.checkpoint_minutes)?;
        if let Some(v) = n.max_speed {
            positive("numerics.max_speed", v)?;
        }
        if !(n.jitter.is_finite() && (0.0..0.5).contains(&n.jitter)) {
            return Err(format!(
                "key `numerics.jitter` = {}: must be at least 0 and below 0.5 (a fraction of the spacing)",
                n.jitter
            ));
        }
        finite3("gravity", &self.gravity)?;
        let d = &self.domain;
        ordered_box("domain", &d.min, &d.max)?;
        for a in 0..3 {
            if d.periodic[a] {
                let cells = (d.max[a] - d.min[a]) / n.spacing;
                if (cells - cells.round()).abs() > 1e-6 {
                    return Err(format!(
                        "key `domain.max` = {:?}: the periodic length along {} ({} m) must be a multiple of numerics.spacing ({} m)",
                        d.max,
                        AXES[a],
                        d.max[a] - d.min[a],
                        n.spacing
                    ));
                }
            }
        }
        self.validate_materials()?;
        self.validate_geometry()?;
        for (k, o) in self.observers.iter().enumerate() {
            let block = match o {
                Observer::HydrostaticPressure { block }
                | Observer::DamBreak { block }
                | Observer::SoilColumn { block } => block,
                Observer::Floating { block, body } => {
                    if !self.bodies.iter().any(|b| &b.name == body) {
                        return Err(format!(
                            "key `observers[{k}].body` = \"{body}\": no body of that name"
                        ));
                    }
                    block
                }
                Observer::SoilCollapse { block, reference } => {
                    if reference != "bui2008" && reference != "none" {
                        return Err(format!("key `observers[{k}].reference` = \"{reference}\": must be \"bui2008\" or \"none\""));
                    }
                    block
                }
            };
            let Some(b) = self.blocks.iter().find(|b| &b.name == block) else {
                return Err(format!(
                    "key `observers[{k}].block` = \"{block}\": no block of that name"
                ));
            };
            let is_soil = self
                .materials
                .iter()
                .any(|m| m.name() == b.material && matches!(m, Material::Soil(_)));
            if is_soil
                != matches!(
                    o,
                    Observer::SoilColumn { .. } | Observer::SoilCollapse { .. }
                )
            {
                return Err(format!(
                    "key `observers[{k}].block` = \"{block}\": this observer needs a {} block",
                    if is_soil { "water" } else { "soil" }
                ));
            }
        }
        Ok(())
    }

    fn validate_materials(&self) -> Result<(), String> {
        if self.materials.is_empty() {
            return Err("key `materials`: at least one material is needed".into());
        }
        for (k, m) in self.materials.iter().enumerate() {
            if self.materials[..k].iter().any(|o| o.name() == m.name()) {
                return Err(format!(
                    "key `materials[{k}].name` = \"{}\": used twice",
                    m.name()
                ));
            }
            match m {
                Material::Water(w) => {
                    positive(&format!("materials[{k}].density"), w.density)?;
                    positive(&format!("materials[{k}].sound_speed"), w.sound_speed)?;
                    positive(&format!("materials[{k}].gamma"), w.gamma)?;
                    non_negative(
                        &format!("materials[{k}].viscosity_alpha"),
                        w.viscosity_alpha,
                    )?;
                    non_negative(&format!("materials[{k}].viscosity_beta"), w.viscosity_beta)?;
                    non_negative(
                        &format!("materials[{k}].diffusion_delta"),
                        w.diffusion_delta,
                    )?;
                }
                Material::Soil(s) => {
                    positive(&format!("materials[{k}].density"), s.density)?;
                    positive(&format!("materials[{k}].young_modulus"), s.young_modulus)?;
                    if !(s.poisson_ratio >= 0.0 && s.poisson_ratio < 0.5) {
                        return Err(format!(
                            "key `materials[{k}].poisson_ratio` = {}: must be in [0, 0.5)",
                            s.poisson_ratio
                        ));
                    }
                    if !(s.friction_angle >= 0.0 && s.friction_angle < 90.0) {
                        return Err(format!(
                            "key `materials[{k}].friction_angle` = {}: must be in [0, 90) degrees",
                            s.friction_angle
                        ));
                    }
                    if !(s.dilatancy_angle >= 0.0 && s.dilatancy_angle <= s.friction_angle) {
                        return Err(format!(
                            "key `materials[{k}].dilatancy_angle` = {}: must be in [0, friction_angle] degrees",
                            s.dilatancy_angle
                        ));
                    }
                    non_negative(&format!("materials[{k}].cohesion"), s.cohesion)?;
                    non_negative(
                        &format!("materials[{k}].viscosity_alpha"),
                        s.viscosity_alpha,
                    )?;
                    non_negative(&format!("materials[{k}].viscosity_beta"), s.viscosity_beta)?;
                    if let Some(e) = s.artificial_stress {
                        non_negative(&format!("materials[{k}].artificial_stress"), e)?;
                    }
                    if s.friction_angle == 0.0 && s.cohesion == 0.0 {
                        return Err(format!("key `materials[{k}].cohesion` = 0: with friction_angle 0 the soil has no strength"));
                    }
                }
            }
        }
        let waters = self
            .materials
            .iter()
            .filter(|m| matches!(m, Material::Water(_)))
            .count();
        let soils = self
            .materials
            .iter()
            .filter(|m| matches!(m, Material::Soil(_)))
            .count();
        if waters + soils > 1 {
            return Err(
                "key `materials`: one medium material (water or soil) per scene is supported"
                    .into(),
            );
        }
        Ok(())
    }

    /// The domain, blocks, tanks and bodies: inside the domain and each other as the builder
    /// needs them, and a scene of at most 5e7 particles.
    fn validate_geometry(&self) -> Result<(), String> {
        self.validate_cells()?;
        let mut estimate = 0.0;
        for k in 0..self.blocks.len() {
            estimate += self.validate_block(k)?;
        }
        for k in 0..self.walls.len() {
            estimate += self.validate_tank(k)?;
        }
        if self
            .walls
            .windows(2)
            .any(|w| w[0].slip != w[1].slip || w[0].friction_angle != w[1].friction_angle)
        {
            return Err(
                "key `walls`: all tanks of a scene must share one `slip` (and `friction_angle`)"
                    .into(),
            );
        }
        let dx = self.numerics.spacing;
        if estimate > 5.0e7 {
            return Err(format!("key `numerics.spacing` = {dx}: the scene would have about {estimate:.0} particles (limit 5e7)"));
        }
        for k in 0..self.bodies.len() {
            self.validate_body(k)?;
        }
        if self.blocks.is_empty() && self.bodies.is_empty() {
            return Err("key `blocks`: the scene has no medium particles and no body".into());
        }
        Ok(())
    }

    /// Neighbour cells are at least half a kernel support (h) wide: at most [`MAX_CELLS`].
    fn validate_cells(&self) -> Result<(), String> {
        let d = &self.domain;
        let dx = self.numerics.spacing;
        let cells: f64 = (0..3)
            .map(|a| ((d.max[a] - d.min[a]) / (self.numerics.h_factor * dx)).max(1.0))
            .product();
        if cells > MAX_CELLS as f64 {
            return Err(format!(
                "key `domain` = {:?}..{:?}: needs about {cells:.3e} neighbour cells at numerics.spacing = {dx} m (limit {MAX_CELLS}); shrink the domain or enlarge the spacing",
                d.min, d.max
            ));
        }
        Ok(())
    }

    /// Block `k`: a box of a known material inside the domain and the tanks, overlapping no
    /// earlier block; returns its particle count's estimate.
    fn validate_block(&self, k: usize) -> Result<f64, String> {
        let (d, dx, b) = (&self.domain, self.numerics.spacing, &self.blocks[k]);
        let key = format!("blocks[{k}]");
        ordered_box(&key, &b.min, &b.max)?;
        if !self.materials.iter().any(|m| m.name() == b.material) {
            return Err(format!(
                "key `{key}.material` = \"{}\": no material of that name",
                b.material
            ));
        }
        for a in 0..3 {
            if b.min[a] < d.min[a] - 1e-9 || b.max[a] > d.max[a] + 1e-9 {
                return Err(format!(
                    "key `{key}` = {:?}..{:?}: outside the domain {:?}..{:?} along {}",
                    b.min, b.max, d.min, d.max, AXES[a]
                ));
            }
        }
        for (o, other) in self.blocks[..k].iter().enumerate() {
            if (0..3).all(|a| b.min[a] < other.max[a] - 1e-9 && other.min[a] < b.max[a] - 1e-9) {
                return Err(format!(
                    "key `{key}` = {:?}..{:?}: overlaps blocks[{o}] (\"{}\")",
                    b.min, b.max, other.name
                ));
            }
        }
        if !self.walls.is_empty() {
            // Inside the box spanned by the tanks (a scene may build its walls from several).
            let lo = |a: usize| {
                self.walls
                    .iter()
                    .map(|t| t.min[a])
                    .fold(f64::INFINITY, f64::min)
            };
            let hi = |a: usize| {
                self.walls
                    .iter()
                    .map(|t| t.max[a])
                    .fold(f64::NEG_INFINITY, f64::max)
            };
            let inside_a_tank = (0..3)
                .all(|a| d.periodic[a] || (b.min[a] >= lo(a) - 1e-9 && b.max[a] <= hi(a) + 1e-9));
            if !inside_a_tank {
                return Err(format!(
                    "key `{key}` = {:?}..{:?}: not inside the tanks of `walls`",
                    b.min, b.max
                ));
            }
        }
        Ok((0..3).map(|a| (b.max[a] - b.min[a]) / dx).product::<f64>())
    }

    /// Tank `k`: its layers, slip and open faces, and its walls inside the domain; returns its
    /// particle count's estimate.
    fn validate_tank(&self, k: usize) -> Result<f64, String> {
        let (d, dx, t) = (&self.domain, self.numerics.spacing, &self.walls[k]);
        let key = format!("walls[{k}]");
        ordered_box(&key, &t.min, &t.max)?;
        if t.layers == 0 {
            return Err(format!("key `{key}.layers` = 0: must be at least 1"));
        }
        self.validate_slip(&key, t)?;
        for f in &t.open {
            if !["-x", "+x", "-y", "+y", "-z", "+z"].contains(&f.as_str()) {
                return Err(format!(
                    "key `{key}.open` = \"{f}\": faces are -x, +x, -y, +y, -z, +z"
                ));
            }
        }
        let pad = t.layers as f64 * dx;
        let faces = [["-x", "+x"], ["-y", "+y"], ["-z", "+z"]];
        for a in 0..3 {
            let open = |f: &str| t.open.iter().any(|o| o == f);
            let lo = if open(faces[a][0]) {
                t.min[a]
            } else {
                t.min[a] - pad
            };
            let hi = if open(faces[a][1]) {
                t.max[a]
            } else {
                t.max[a] + pad
            };
            if !d.periodic[a] && (lo < d.min[a] - 1e-9 || hi > d.max[a] + 1e-9) {
                return Err(format!(
                    "key `{key}` = {:?}..{:?}: the tank with its {} wall layers leaves the domain along {}",
                    t.min, t.max, t.layers, AXES[a]
                ));
            }
        }
        // Along a periodic axis a tank spans the whole domain.
        Ok((0..3)
            .map(|a| {
                if d.periodic[a] {
                    (d.max[a] - d.min[a]) / dx
                } else {
                    (t.max[a] - t.min[a] + 2.0 * pad) / dx
                }
            })
            .product::<f64>())
    }

    /// A Coulomb tank needs a friction angle from 0 to below 90 degrees, and soil.
    fn validate_slip(&self, key: &str, t: &super::schema::Tank) -> Result<(), String> {
        let soil = self
            .materials
            .iter()
            .any(|m| matches!(m, Material::Soil(_)));
        match (t.slip, t.friction_angle) {
            (Slip::Coulomb, None) => Err(format!(
                "key `{key}.friction_angle`: missing, `slip = \"coulomb\"` needs the wall friction angle (degrees)"
            )),
            (Slip::Coulomb, Some(d)) if !(d.is_finite() && (0.0..90.0).contains(&d)) => Err(
                format!("key `{key}.friction_angle` = {d}: must be from 0 to below 90 degrees"),
            ),
            (Slip::Coulomb, Some(_)) if !soil => Err(format!(
                "key `{key}.slip` = \"coulomb\": Coulomb walls are for soil scenes"
            )),
            _ => Ok(()),
        }
    }

    /// Body `k`: finite, not both held and moving, at least a spacing across, inside the
    /// domain and out of every wall, of a known variant and a name of its own.
    fn validate_body(&self, k: usize) -> Result<(), String> {
        let (d, dx, b) = (&self.domain, self.numerics.spacing, &self.bodies[k]);
        let key = format!("bodies[{k}]");
        finite3(&format!("{key}.center"), &b.center)?;
        finite3(&format!("{key}.velocity"), &b.velocity)?;
        finite3(&format!("{key}.angular_velocity"), &b.angular_velocity)?;
        if b.held && (b.velocity != [0.0; 3] || b.angular_velocity != [0.0; 3]) {
            return Err(format!(
                "key `{key}.held` = true: a held body cannot have an initial velocity or angular velocity"
            ));
        }
        positive(&format!("{key}.density"), b.density)?;
        for a in 0..3 {
            positive(&format!("{key}.size"), b.size[a])?;
            if b.size[a] < dx * (1.0 - 1e-9) {
                return Err(format!(
                    "key `{key}.size` = {:?}: smaller than numerics.spacing ({dx} m) along {}",
                    b.size, AXES[a]
                ));
            }
            let (lo, hi) = (b.center[a] - 0.5 * b.size[a], b.center[a] + 0.5 * b.size[a]);
            if lo < d.min[a] - 1e-9 || hi > d.max[a] + 1e-9 {
                return Err(format!(
                    "key `{key}.center` = {:?}: the body leaves the domain along {}",
                    b.center, AXES[a]
                ));
            }
        }
        if crate::rigid::Variant::by_name(&b.variant).is_none() {
            return Err(format!(
                "key `{key}.variant` = \"{}\": unknown (known: {})",
                b.variant,
                crate::rigid::Variant::names().join(", ")
            ));
        }
        if self.bodies[..k].iter().any(|o| o.name == b.name) {
            return Err(format!("key `{key}.name` = \"{}\": used twice", b.name));
        }
        if let Some([t0, t1]) = b.drift_window {
            if !(t0.is_finite() && t1.is_finite() && t0 >= 0.0 && t1 > t0) {
                return Err(format!(
                    "key `{key}.drift_window` = [{t0}, {t1}]: must be 0 <= start < end"
                ));
            }
        }
        // A body inside a block takes the medium's place (`scenario::build`); inside a wall it
        // cannot.
        for (t, tank) in self.walls.iter().enumerate() {
            if let Some(face) = body_in_wall(b, tank, &self.domain, dx) {
                return Err(format!(
                    "key `{key}.center` = {:?}: the body \"{}\" overlaps the {face} wall of walls[{t}]",
                    b.center, b.name
                ));
            }
        }
        Ok(())
    }
}

/// The closed face of `tank` whose wall layers the box of body `b` overlaps, if any.
fn body_in_wall(
    b: &super::schema::Body,
    tank: &super::schema::Tank,
    domain: &super::schema::DomainSpec,
    dx: f64,
) -> Option<&'static str> {
    let names = [["-x", "+x"], ["-y", "+y"], ["-z", "+z"]];
    let pad = tank.layers as f64 * dx;
    let (lo, hi): (Vec<f64>, Vec<f64>) = (0..3)
        .map(|a| (b.center[a] - 0.5 * b.size[a], b.center[a] + 0.5 * b.size[a]))
        .unzip();
    // The body must reach into the tank's outer box along every axis to touch a wall.
    let mut faces = Vec::new();
    for a in 0..3 {
        if domain.periodic[a] {
            continue;
        }
        let closed = |s: usize| !tank.open.iter().any(|f| f == names[a][s]);
        let outer_lo = tank.min[a] - if closed(0) { pad } else { 0.0 };
        let outer_hi = tank.max[a] + if closed(1) { pad } else { 0.0 };
        if hi[a] <= outer_lo + 1e-9 || lo[a] >= outer_hi - 1e-9 {
            return None;
        }
        if closed(0) && lo[a] < tank.min[a] - 1e-9 {
            faces.push(names[a][0]);
        }
        if closed(1) && hi[a] > tank.max[a] + 1e-9 {
            faces.push(names[a][1]);
        }
    }
    faces.first().copied()
}
