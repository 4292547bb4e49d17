//! `Plan::shifted`, the warm start of the next tick: one step later, so the first state and
//! input drop out, the last input repeats and the last state is extrapolated linearly
//! (x_H + (x_H - x_{H-1})); a one-step plan keeps its only state, an empty plan stays empty.

use diffdrive::control::mpc::{Plan, State};
use nalgebra::Vector2;

fn state(c: f64) -> State {
    State::from_fn(|i, _| c + i as f64)
}

#[test]
fn shifted_drops_the_first_step_and_extrapolates_the_last() {
    let plan = Plan {
        x: vec![state(0.0), state(1.0), state(3.0)],
        u: vec![
            Vector2::new(1.0, 0.1),
            Vector2::new(2.0, 0.2),
            Vector2::new(3.0, 0.3),
        ],
        rho: 0.25,
        ..Plan::default()
    };
    let s = plan.shifted();
    assert_eq!(s.x, vec![state(1.0), state(3.0), state(5.0)]);
    assert_eq!(
        s.u,
        vec![
            Vector2::new(2.0, 0.2),
            Vector2::new(3.0, 0.3),
            Vector2::new(3.0, 0.3)
        ]
    );
    assert_eq!(s.rho, 0.25);
}

#[test]
fn shifted_one_step_plan_keeps_its_state() {
    let plan = Plan {
        x: vec![state(2.0)],
        u: vec![Vector2::new(1.0, -0.5)],
        rho: 0.0,
        ..Plan::default()
    };
    let s = plan.shifted();
    assert_eq!(s.x, vec![state(2.0)]);
    assert_eq!(s.u, vec![Vector2::new(1.0, -0.5)]);
    assert_eq!(Plan::default().shifted(), Plan::default());
}

/// Five steps: the extrapolation reads the last two states x_5 and x_4 (2 x_5 - x_4). (With
/// three or four steps the index h - 2 of the second-to-last state equals h / 2, so those plans
/// cannot tell a wrong index of that kind.)
#[test]
fn shifted_five_step_plan_extrapolates_from_its_last_two_states() {
    let plan = Plan {
        x: [0.0, 1.0, 3.0, 6.0, 10.0].map(state).to_vec(),
        u: vec![Vector2::new(1.0, 0.5); 5],
        rho: 0.0,
        ..Plan::default()
    };
    let s = plan.shifted();
    assert_eq!(s.x, [1.0, 3.0, 6.0, 10.0, 14.0].map(state).to_vec());
    assert_eq!(s.u, vec![Vector2::new(1.0, 0.5); 5]);
}
