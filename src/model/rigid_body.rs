//! The rigid body: mass properties, the equations about a generic pole P
//! (2.6)-(2.23) and their centre-of-gravity form (2.24)-(2.30).
//!
//! All vectors are body-axis components (the body triad B of the chapter);
//! SI units: kg, m, kg m^2, m/s, rad/s, N, N m.

use crate::error::{Error, Result};
use crate::model::scalar::{lift, Scalar};
use nalgebra::{Matrix3, Matrix6, SMatrix, Vector3, Vector6};

/// The cross-product (skew) matrix `[a]x` with `[a]x b = a x b`.
pub fn cross_matrix<D: Scalar>(a: &Vector3<D>) -> Matrix3<D> {
    let z = D::zero();
    Matrix3::new(z, -a[2], a[1], a[2], z, -a[0], -a[1], a[0], z)
}

/// Cross product `a x b`, written out (no `RealField` bound needed).
#[inline(always)]
pub fn cross<D: Scalar>(a: &Vector3<D>, b: &Vector3<D>) -> Vector3<D> {
    Vector3::new(
        a[1] * b[2] - a[2] * b[1],
        a[2] * b[0] - a[0] * b[2],
        a[0] * b[1] - a[1] * b[0],
    )
}

/// Mass and inertia of an aircraft symmetric about its body x-z plane, at
/// the centre of gravity G, in body axes (2.24).
///
/// `jxz` is the product of inertia `integral of x z dm` (kg m^2): it enters
/// the tensor with a minus sign, `J = [[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0,
/// Jz]]`, as the scalar equations (2.30d-f) show (the extraction lost the
/// signs of (2.24)).
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct MassProperties {
    /// Mass `m` (kg).
    pub m: f64,
    /// Moment of inertia about body x, `Jx` (kg m^2).
    pub jx: f64,
    /// Moment of inertia about body y, `Jy` (kg m^2).
    pub jy: f64,
    /// Moment of inertia about body z, `Jz` (kg m^2).
    pub jz: f64,
    /// Product of inertia `Jxz = integral x z dm` (kg m^2).
    pub jxz: f64,
}

impl MassProperties {
    /// Build and validate: `m > 0`, all finite, and the inertia tensor
    /// positive definite (`Jx > 0`, `Jy > 0`, `Jz > 0`, `Jx Jz > Jxz^2`) and
    /// physically realizable (triangle inequalities `Jx + Jy >= Jz`, etc.).
    pub fn new(m: f64, jx: f64, jy: f64, jz: f64, jxz: f64) -> Result<Self> {
        let mp = Self { m, jx, jy, jz, jxz };
        mp.validate()?;
        Ok(mp)
    }

    /// Check the properties; the error names the offending field.
    pub fn validate(&self) -> Result<()> {
        let bad = |field: &str, reason: String| {
            Err(Error::InvalidParameter {
                field: field.into(),
                reason,
            })
        };
        for (name, v) in [
            ("m", self.m),
            ("Jx", self.jx),
            ("Jy", self.jy),
            ("Jz", self.jz),
            ("Jxz", self.jxz),
        ] {
            if !v.is_finite() {
                return bad(name, format!("must be finite, got {v}"));
            }
        }
        if self.m <= 0.0 {
            return bad("m", format!("mass must be positive, got {} kg", self.m));
        }
        for (name, v) in [("Jx", self.jx), ("Jy", self.jy), ("Jz", self.jz)] {
            if v <= 0.0 {
                return bad(
                    name,
                    format!("moment of inertia must be positive, got {v} kg m^2"),
                );
            }
        }
        if self.jx * self.jz <= self.jxz * self.jxz {
            return bad(
                "Jxz",
                format!(
                    "inertia tensor is not positive definite: Jx Jz = {} <= Jxz^2 = {}",
                    self.jx * self.jz,
                    self.jxz * self.jxz
                ),
            );
        }
        // Triangle inequalities on the principal moments (a real mass
        // distribution has each principal moment at most the sum of the
        // other two). With Jxz = 0 the principal moments are Jx, Jy, Jz; else
        // the x-z pair is rotated and the larger of Jx, Jz is named.
        let mean = 0.5 * (self.jx + self.jz);
        let rad = (0.25 * (self.jx - self.jz).powi(2) + self.jxz * self.jxz).sqrt();
        let (big, small) = (mean + rad, mean - rad);
        let (big_name, small_name) = if self.jx >= self.jz {
            ("Jx", "Jz")
        } else {
            ("Jz", "Jx")
        };
        let tol = 1e-12 * (big + small + self.jy);
        let what = |n: &str| {
            if self.jxz == 0.0 {
                n.to_string()
            } else {
                format!("the principal moment nearest {n}")
            }
        };
        for (a, b, c, name, desc) in [
            (big, self.jy, small, big_name, what(big_name)),
            (self.jy, big, small, "Jy", "Jy".to_string()),
            (small, big, self.jy, small_name, what(small_name)),
        ] {
            if a > b + c + tol {
                return bad(
                    name,
                    format!(
                        "inertia violates the triangle inequality: {desc} = {a} kg m^2 exceeds the sum of the other two principal moments ({b} + {c})"
                    ),
                );
            }
        }
        Ok(())
    }

    /// The inertia tensor at G in body axes, (2.24) (kg m^2).
    pub fn inertia(&self) -> Matrix3<f64> {
        Matrix3::new(
            self.jx, 0.0, -self.jxz, 0.0, self.jy, 0.0, -self.jxz, 0.0, self.jz,
        )
    }
}

/// Inertial terms of the centre-of-gravity equations (2.25a):
/// `m (v' + omega x v)` (N), body axes.
pub fn translational_inertia<D: Scalar>(
    m: f64,
    v: &Vector3<D>,
    omega: &Vector3<D>,
    v_dot: &Vector3<D>,
) -> Vector3<D> {
    translational_inertia_p(lift::<D>(m), v, omega, v_dot)
}

/// [`translational_inertia`] with the mass `m` (kg) itself a scalar, for
/// derivatives with respect to it (2.25a).
pub fn translational_inertia_p<D: Scalar>(
    m: D,
    v: &Vector3<D>,
    omega: &Vector3<D>,
    v_dot: &Vector3<D>,
) -> Vector3<D> {
    let c = cross(omega, v);
    Vector3::new(
        (v_dot[0] + c[0]) * m,
        (v_dot[1] + c[1]) * m,
        (v_dot[2] + c[2]) * m,
    )
}

/// The inertia tensor (2.24) from scalar moments and product of inertia
/// (kg m^2): `[[Jx, 0, -Jxz], [0, Jy, 0], [-Jxz, 0, Jz]]`.
pub fn inertia_tensor<D: Scalar>(jx: D, jy: D, jz: D, jxz: D) -> Matrix3<D> {
    let z = D::zero();
    Matrix3::new(jx, z, -jxz, z, jy, z, -jxz, z, jz)
}

/// Inertial terms of the centre-of-gravity equations (2.25b):
/// `J omega' + omega x (J omega)` (N m), body axes, with `J` of (2.24). In
/// scalar form these are the left sides of (2.30d-f).
pub fn rotational_inertia<D: Scalar>(
    mp: &MassProperties,
    omega: &Vector3<D>,
    omega_dot: &Vector3<D>,
) -> Vector3<D> {
    rotational_inertia_p(&mp.inertia().map(lift::<D>), omega, omega_dot)
}

/// [`rotational_inertia`] with the inertia tensor `j` (kg m^2) itself
/// scalar-valued, for derivatives with respect to it (2.25b).
pub fn rotational_inertia_p<D: Scalar>(
    j: &Matrix3<D>,
    omega: &Vector3<D>,
    omega_dot: &Vector3<D>,
) -> Vector3<D> {
    let jw = mat_vec(j, omega);
    let jwd = mat_vec(j, omega_dot);
    let c = cross(omega, &jw);
    Vector3::new(jwd[0] + c[0], jwd[1] + c[1], jwd[2] + c[2])
}

/// `m v` for a 3x3 matrix and a vector, written out (on dual numbers this
/// avoids nalgebra's generic matrix-product kernel, which copies the large
/// scalars).
#[inline(always)]
pub fn mat_vec<D: Scalar>(m: &Matrix3<D>, v: &Vector3<D>) -> Vector3<D> {
    Vector3::new(
        m[(0, 0)] * v[0] + m[(0, 1)] * v[1] + m[(0, 2)] * v[2],
        m[(1, 0)] * v[0] + m[(1, 1)] * v[1] + m[(1, 2)] * v[2],
        m[(2, 0)] * v[0] + m[(2, 1)] * v[1] + m[(2, 2)] * v[2],
    )
}

/// The mass distribution about a generic body-fixed pole P (2.14), (2.18):
/// mass `m`, static-moment tensor `S_P = integral [r_PQ]x dm = m [r_PG]x`
/// and inertia tensor `J_P = -integral [r_PQ]x [r_PQ]x dm`.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct PoleMass {
    /// Mass `m` (kg).
    pub m: f64,
    /// Static-moment tensor `S_P` (kg m), skew: `S_P^T = -S_P`.
    pub s_p: Matrix3<f64>,
    /// Inertia tensor about P, `J_P` (kg m^2).
    pub j_p: Matrix3<f64>,
}

impl PoleMass {
    /// The mass distribution about G (static moment zero, (2.24)).
    pub fn at_cg(mp: &MassProperties) -> Self {
        Self {
            m: mp.m,
            s_p: Matrix3::zeros(),
            j_p: mp.inertia(),
        }
    }

    /// The mass distribution about the pole P with `r_pg` the position of G
    /// from P (m, body axes): `S_P = m [r_PG]x` and, by the parallel-axis
    /// theorem, `J_P = J_G + m (|r|^2 I - r r^T)`.
    pub fn about_pole(mp: &MassProperties, r_pg: &Vector3<f64>) -> Self {
        let m = mp.m;
        Self {
            m,
            s_p: cross_matrix(r_pg) * m,
            j_p: mp.inertia()
                + (Matrix3::identity() * r_pg.norm_squared() - r_pg * r_pg.transpose()) * m,
        }
    }

    /// The generalized mass matrix of (2.21), `M_P = [[m I, S_P^T], [S_P, J_P]]`.
    pub fn mass_matrix(&self) -> Matrix6<f64> {
        let mut mm = Matrix6::zeros();
        mm.fixed_view_mut::<3, 3>(0, 0)
            .copy_from(&(Matrix3::identity() * self.m));
        mm.fixed_view_mut::<3, 3>(0, 3)
            .copy_from(&self.s_p.transpose());
        mm.fixed_view_mut::<3, 3>(3, 0).copy_from(&self.s_p);
        mm.fixed_view_mut::<3, 3>(3, 3).copy_from(&self.j_p);
        mm
    }

    /// The residual of (2.23), `M_P w' + w^sw (M_P w) - r_P`, with the
    /// generalized velocity `w = (v_P, omega)` (2.20) and generalized force
    /// `r_P = (f, m_P)` (N, N m about P). Zero for a motion that satisfies
    /// the equations of motion about P.
    pub fn residual<D: Scalar>(
        &self,
        w_dot: &Vector6<D>,
        w: &Vector6<D>,
        r_p: &Vector6<D>,
    ) -> Vector6<D> {
        let mm = self.mass_matrix().map(lift::<D>);
        mm * w_dot + south_west_cross(w) * (mm * w) - r_p
    }
}

/// The south-west cross-product operator of (2.22):
/// `w^sw = [[ [omega]x, 0 ], [ [v]x, [omega]x ]]` for `w = (v, omega)`.
pub fn south_west_cross<D: Scalar>(w: &Vector6<D>) -> SMatrix<D, 6, 6> {
    let v = Vector3::new(w[0], w[1], w[2]);
    let om = Vector3::new(w[3], w[4], w[5]);
    let wx = cross_matrix(&om);
    let vx = cross_matrix(&v);
    let mut out = SMatrix::<D, 6, 6>::zeros();
    out.fixed_view_mut::<3, 3>(0, 0).copy_from(&wx);
    out.fixed_view_mut::<3, 3>(3, 0).copy_from(&vx);
    out.fixed_view_mut::<3, 3>(3, 3).copy_from(&wx);
    out
}
