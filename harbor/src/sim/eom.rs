//! The generated equations of motion (crate `harbor-eom`) behind [`CraneEquations`]: the one
//! place where the simulator meets the generated code.

use super::run::CraneEquations;
use crate::config::Crane;
use crate::ship::MotionSample;
use crane::Prescribed as ShipMotion;
use harbor_eom::{crane, crane_held};
use nalgebra::{Vector2, Vector3};

/// The paper's crane with the parameters of a scenario.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct GeneratedCrane {
    pub params: crane::Params,
}

impl GeneratedCrane {
    /// From the `[crane]` table of a scenario.
    pub fn new(c: &Crane) -> Self {
        Self {
            params: crane::Params {
                m_t: c.m_t,
                m_p: c.m_p,
                h: c.h,
                l: c.l,
                x: c.x,
                g: c.g,
            },
        }
    }
}

/// The ship motion in the generated crate's form.
pub fn ship_motion(s: &MotionSample) -> ShipMotion {
    ShipMotion {
        z: s.heave[0],
        z_d: s.heave[1],
        z_dd: s.heave[2],
        phi: s.roll[0],
        phi_d: s.roll[1],
        phi_dd: s.roll[2],
        psi: s.pitch[0],
        psi_d: s.pitch[1],
        psi_dd: s.pitch[2],
    }
}

impl CraneEquations for GeneratedCrane {
    fn free(
        &self,
        q: [f64; 3],
        q_d: [f64; 3],
        ship: &MotionSample,
        f_y: f64,
    ) -> Result<[f64; 3], String> {
        crane::accelerations(
            &self.params,
            &Vector3::from(q),
            &Vector3::from(q_d),
            &ship_motion(ship),
            &crane::Inputs { f_y },
        )
        .map(|a| [a[0], a[1], a[2]])
        .map_err(|e| e.to_string())
    }

    fn held(
        &self,
        y: f64,
        q: [f64; 2],
        q_d: [f64; 2],
        ship: &MotionSample,
    ) -> Result<[f64; 2], String> {
        let p = &self.params;
        let held = crane_held::Params {
            m_t: p.m_t,
            m_p: p.m_p,
            h: p.h,
            l: p.l,
            x: p.x,
            g: p.g,
            y,
        };
        let s = ship_motion(ship);
        crane_held::accelerations(
            &held,
            &Vector2::from(q),
            &Vector2::from(q_d),
            &crane_held::Prescribed {
                z: s.z,
                z_d: s.z_d,
                z_dd: s.z_dd,
                phi: s.phi,
                phi_d: s.phi_d,
                phi_dd: s.phi_dd,
                psi: s.psi,
                psi_d: s.psi_d,
                psi_dd: s.psi_dd,
            },
        )
        .map(|a| [a[0], a[1]])
        .map_err(|e| e.to_string())
    }
}
