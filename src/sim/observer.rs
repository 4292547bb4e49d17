//! Observers of the simulation loop, the Rapier way (its `EventHandler` and `PhysicsHooks`): the
//! loop calls them at every inner and outer tick; they watch, they never steer. Progress bars, QP
//! dumps and horizon capture are observers; `()` is the one that does nothing.

use crate::control::Command;
use crate::plant::Measurement;

/// Hooks called by [`crate::sim::simulate`]. `O` is the outer loop's type, so an observer of the
/// racing MPC can read its plan; observers of any outer loop implement `Observer<O>` for all `O`.
pub trait Observer<O: ?Sized> {
    /// After the inner loop computed its voltages for sample time `m.t`, before the plant steps.
    fn on_inner_tick(&mut self, _m: &Measurement, _cmd: &Command) {}
    /// After the outer loop produced `cmd` from `m` (at every outer tick).
    fn on_outer_tick(&mut self, _m: &Measurement, _cmd: &Command, _outer: &O) {}
}

impl<O: ?Sized> Observer<O> for () {}

impl<O: ?Sized, A: Observer<O>, B: Observer<O>> Observer<O> for (A, B) {
    fn on_inner_tick(&mut self, m: &Measurement, cmd: &Command) {
        self.0.on_inner_tick(m, cmd);
        self.1.on_inner_tick(m, cmd);
    }
    fn on_outer_tick(&mut self, m: &Measurement, cmd: &Command, outer: &O) {
        self.0.on_outer_tick(m, cmd, outer);
        self.1.on_outer_tick(m, cmd, outer);
    }
}

impl<O: ?Sized, A: Observer<O> + ?Sized> Observer<O> for &mut A {
    fn on_inner_tick(&mut self, m: &Measurement, cmd: &Command) {
        (**self).on_inner_tick(m, cmd);
    }
    fn on_outer_tick(&mut self, m: &Measurement, cmd: &Command, outer: &O) {
        (**self).on_outer_tick(m, cmd, outer);
    }
}

/// An observer that calls a closure with the simulated time at every outer tick (progress bars).
pub struct OnOuterTick<F: FnMut(f64)>(pub F);

impl<O: ?Sized, F: FnMut(f64)> Observer<O> for OnOuterTick<F> {
    fn on_outer_tick(&mut self, m: &Measurement, _cmd: &Command, _outer: &O) {
        (self.0)(m.t);
    }
}
