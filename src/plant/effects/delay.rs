//! A delay of a whole number of samples: what is pushed comes out that many pushes later.

use std::collections::VecDeque;

/// A first-in first-out line of `steps` samples.
#[derive(Clone, Debug)]
pub struct DelayLine<T: Copy> {
    line: VecDeque<T>,
    steps: usize,
}

impl<T: Copy> DelayLine<T> {
    /// A line of `steps` samples, every one holding `fill` (what came in before the start).
    pub fn new(steps: usize, fill: T) -> DelayLine<T> {
        DelayLine {
            line: std::iter::repeat_n(fill, steps).collect(),
            steps,
        }
    }

    /// Puts `x` in and returns the value pushed `steps` pushes ago (`x` itself for no delay).
    pub fn push(&mut self, x: T) -> T {
        if self.steps == 0 {
            return x;
        }
        self.line.push_back(x);
        self.line.pop_front().unwrap_or(x)
    }

    /// Refills every sample of the line with `x`.
    pub fn fill(&mut self, x: T) {
        self.line.iter_mut().for_each(|v| *v = x);
    }

    /// The delay, samples.
    pub fn steps(&self) -> usize {
        self.steps
    }
}
