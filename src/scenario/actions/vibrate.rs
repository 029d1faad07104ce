//! `vibrate`: a tilted tray shaken with a fading vibration, so that table friction does not hold
//! the part short of its stable pose in the fence corner (see [`crate::sim::Vibration`]).

use super::super::run::{Runner, Stop};
use crate::geometry::Vector;
use crate::log::Level;
use crate::sim::Vibration;

impl Runner<'_> {
    pub(in crate::scenario) fn vibrate(
        &mut self,
        part: &str,
        tilt: Vector,
        shake: f64,
        boost: f64,
        duration: f64,
    ) -> Result<(), Stop> {
        let i = self.index(part);
        let v = Vibration {
            tilt,
            shake,
            boost,
            steps: self.steps_for(duration) as usize,
        };
        self.log.event(
            self.sim.time(),
            Level::Info,
            "vibrate",
            &format!(
                "vibrate `{part}` for {duration} s: tilt ({:.3}, {:.3}) units/s², shake {shake} × tilt, boost {boost}",
                tilt.x, tilt.y
            ),
        )?;
        for k in 0..v.steps {
            let push = v.push(k, &mut self.rng);
            self.sim.set_push(i, Some(push));
            self.step()?;
        }
        self.sim.set_push(i, Some(tilt));
        Ok(())
    }
}
