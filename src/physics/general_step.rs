//! The general step: the equations of [`super::dynamics`] (hoisting,
//! trolley travel, drag, wind, a boom driven through its inertia) and of
//! [`super::hook`] (the hook block as a second mass) as systems for the
//! [`super::stage_solver`]: the state in one flat array, the rates at each
//! node evaluated once per node and sweep, the work ledger's powers and a
//! driven boom's angular impulse integrated by the same quadrature.
//!
//! States (boom axes):
//!
//! ```text
//! prescribed slew         y = (u, Ω)                              N = 6,  kinematic: u
//! driven boom             y = (u, φ, Ω, φ̇, ∫(φ̇_ref − φ̇))           N = 9,  kinematic: u, φ
//! hook block, prescribed  y = (u1, u2, Ω1, Ω2)                    N = 12, kinematic: u1, u2
//! hook block, driven      y = (u1, u2, φ, Ω1, Ω2, φ̇, ∫)            N = 15, kinematic: u1, u2, φ
//! ```

use super::air::{Air, AirField};
use super::dynamics::{self, Driven};
use super::gauss_legendre::{at_nodes, C, S};
use super::hook::{self, BoomLoad, HookState, Rigging};
use super::kinematics::{Kinematics, MoveState};
use super::motions::Motions;
use super::params::Params;
use super::stage_solver::{StageSolver, StageSystem, Stages, EXTRAS};
use glam::DVec3;

/// The extras' slots: the powers in the order of [`super::Work`], then the
/// external torque about the slewing axis (a driven boom's angular impulse).
const TORQUE: usize = 7;
/// The ledger's entries ([`super::Work::as_array`]).
pub const LEDGER: usize = 7;
/// The wind's slot in the ledger.
const WIND: usize = 6;

/// The state of a general step: the cable (and, with a hook block, the
/// rigging) and the driven boom.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralState {
    /// u and Ω of the cable, boom axes (tip → payload, or tip → hook).
    pub cable: DVec3,
    pub spin: DVec3,
    /// u2 and Ω2 of the rigging (hook → payload; unused without a hook).
    pub rigging: DVec3,
    pub rigging_spin: DVec3,
    /// A driven boom's (φ, φ̇, ∫ rate error).
    pub boom: [f64; 3],
}

/// The crane on a prescribed slew at a step's nodes (and at its start,
/// for a step from a corner).
struct Prescribed {
    nodes: [Kinematics; S],
    air: [Air; S],
    /// The wind at the nodes in boom axes (x1, y1), m/s, where it blows
    /// on the payload: the same at every evaluation of the step.
    wind: [Option<(f64, f64)>; S],
    start: Option<(Kinematics, Air)>,
    gravity: f64,
    drag: f64,
    mass: f64,
    /// In air that loads no node (drag or none): the nodes' kinematics by
    /// column, for [`Prescribed::still_rates`].
    still: Option<Columns>,
}

/// The kinematics of a step's four nodes by column (what
/// [`Prescribed::still_rates`] reads, node by node in one loop).
#[derive(Debug, Clone, Copy)]
struct Columns {
    /// l, l̇, l̈ (m, m/s, m/s²), R, Ṙ, R̈ (m, m/s, m/s²), φ̇, φ̈ (rad/s, rad/s²).
    length: [f64; S],
    length_rate: [f64; S],
    length_accel: [f64; S],
    radius: [f64; S],
    radius_rate: [f64; S],
    radius_accel: [f64; S],
    rate: [f64; S],
    accel: [f64; S],
}

/// Node `i` of the stages y0 + Z: the vector at components `c..c + 3`.
#[inline(always)]
fn stage3<const N: usize>(y0: &[f64; N], z: &Stages<N>, c: usize, i: usize) -> V3 {
    [
        y0[c] + z[c][i],
        y0[c + 1] + z[c + 1][i],
        y0[c + 2] + z[c + 2][i],
    ]
}

impl Columns {
    /// Node `i`'s kinematics, its slew's rate `rate` and acceleration
    /// `accel` (its angle, which only the wind reads, 0).
    #[inline(always)]
    fn kinematics(&self, i: usize, rate: f64, accel: f64) -> Kinematics {
        let state = |value, rate, accel| MoveState { value, rate, accel };
        Kinematics {
            slew: state(0.0, rate, accel),
            length: state(self.length[i], self.length_rate[i], self.length_accel[i]),
            radius: state(self.radius[i], self.radius_rate[i], self.radius_accel[i]),
        }
    }

    fn of(nodes: &[Kinematics; S]) -> Self {
        Columns {
            length: at_nodes(|i| nodes[i].length.value),
            length_rate: at_nodes(|i| nodes[i].length.rate),
            length_accel: at_nodes(|i| nodes[i].length.accel),
            radius: at_nodes(|i| nodes[i].radius.value),
            radius_rate: at_nodes(|i| nodes[i].radius.rate),
            radius_accel: at_nodes(|i| nodes[i].radius.accel),
            rate: at_nodes(|i| nodes[i].slew.rate),
            accel: at_nodes(|i| nodes[i].slew.accel),
        }
    }
}

#[inline(always)]
fn vec3(y: &[f64], from: usize) -> DVec3 {
    DVec3::new(y[from], y[from + 1], y[from + 2])
}

#[inline(always)]
fn put(out: &mut [f64], from: usize, v: DVec3) {
    out[from] = v.x;
    out[from + 1] = v.y;
    out[from + 2] = v.z;
}

/// What [`dynamics::spin_rate`] and [`dynamics::dynamics`] share at one
/// node, in scalars (boom axes): u, u̇ = Ω × u, the applied acceleration
/// of [`super::frames::applied_acceleration`] and the inertial velocity.
struct NodeTerms {
    u: [f64; 3],
    udot: [f64; 3],
    /// (x, y) of the payload from the slewing axis (z is l u_z).
    from_axis: [f64; 2],
    applied: [f64; 3],
    inertial: [f64; 3],
}

impl Prescribed {
    /// The crane of `p` at a step's `nodes` in their `air` (and, for a
    /// step from a corner, at its `start`).
    fn new(
        nodes: [Kinematics; S],
        air: [Air; S],
        start: Option<(Kinematics, Air)>,
        p: &Params,
    ) -> Self {
        let still = air.iter().all(|a| !a.loads());
        Prescribed {
            wind: Self::boom_wind(&nodes, &air),
            still: still.then(|| Columns::of(&nodes)),
            nodes,
            air,
            start,
            gravity: p.gravity,
            drag: p.drag,
            mass: p.mass,
        }
    }

    /// The wind at each node in boom axes, made once per step (where it
    /// blows on the payload; `None` in still air, where [`Air::force`]
    /// takes the payload's velocity as is).
    fn boom_wind(nodes: &[Kinematics; S], air: &[Air; S]) -> [Option<(f64, f64)>; S] {
        std::array::from_fn(|i| {
            let a = &air[i];
            a.loads()
                .then(|| wind_in_boom(a, nodes[i].slew.value))
                .flatten()
        })
    }

    /// [`StageSystem::dynamic_rates`] in air that loads no node: the
    /// kinematics by column, [`node_terms`], [`NodeTerms::still_pushed`] and
    /// [`NodeTerms::spin_rate`] in one loop over the nodes without a branch
    /// (the same bits; the compiler takes two nodes at a time). `DRAG`: the
    /// drag is not zero.
    #[inline(always)]
    #[allow(clippy::needless_range_loop)] // i: the node, indexing the columns, z and f alike
    fn still_rates<const DRAG: bool>(
        &self,
        c: &Columns,
        y0: &[f64; 6],
        z: &Stages<6>,
        f: &mut Stages<6>,
    ) {
        for i in 0..S {
            let k = c.kinematics(i, c.rate[i], c.accel[i]);
            let n = node_terms(&k, self.gravity, stage3(y0, z, 0, i), stage3(y0, z, 3, i));
            let spin = n.spin_rate(&k, n.still_pushed::<DRAG>(&k, self.drag), None);
            for c in 0..3 {
                f[3 + c][i] = spin[c];
            }
        }
    }

    /// The extras at a node of kinematics `k` from its [`NodeTerms`] `n`
    /// and the wind's force `wind` where the air loads the payload: the
    /// powers of [`dynamics::dynamics`] in its order of operations (the
    /// same bits).
    #[inline(always)]
    fn extras_of(&self, n: &NodeTerms, k: &Kinematics, wind: Option<V3>) -> [f64; EXTRAS] {
        let (drag, m, v) = (self.drag, self.mass, n.inertial);
        let p = n.pushed(k, drag, wind);
        let tension = n.tension(k, p);
        // Without wind its power is 0 · v_in, as dynamics books it.
        let wind_power = dot(wind.unwrap_or([0.0; 3]), v);
        let drag_power = -drag * dot(v, v);
        let cable_moment = -k.radius.value * tension * n.u[0];
        let mut e = [0.0; EXTRAS];
        e[0] = m * (-cable_moment * k.slew.rate);
        e[3] = -m * drag_power;
        e[4] = m * (-tension * k.length.rate);
        e[5] = m * (-tension * k.radius.rate * n.u[1]);
        e[WIND] = m * wind_power;
        e
    }

    /// [`NodeTerms`] at node `i` for the stages y0 + Z.
    #[inline(always)]
    fn node(&self, i: usize, y0: &[f64; 6], z: &Stages<6>) -> NodeTerms {
        let u = [y0[0] + z[0][i], y0[1] + z[1][i], y0[2] + z[2][i]];
        let w = [y0[3] + z[3][i], y0[4] + z[4][i], y0[5] + z[5][i]];
        node_terms(&self.nodes[i], self.gravity, u, w)
    }

    /// [`Air::force`] at node `i` (whose air loads the payload) on the
    /// inertial velocity `v`.
    #[inline(always)]
    fn wind_force(&self, i: usize, v: [f64; 3]) -> [f64; 3] {
        air_force(&self.air[i], self.wind[i], v)
    }
}

/// [`NodeTerms`] at the kinematics `k` (the slew's acceleration the one
/// the applied acceleration takes) for u and Ω, in the order of operations
/// of [`dynamics::dynamics`] (glam's cross product, sums from the left).
#[inline(always)]
fn node_terms(
    k: &Kinematics,
    gravity: f64,
    [ux, uy, uz]: [f64; 3],
    [wx, wy, wz]: [f64; 3],
) -> NodeTerms {
    let (l, ldot) = (k.length.value, k.length.rate);
    // u̇ = Ω × u
    let dx = wy * uz - uy * wz;
    let dy = wz * ux - uz * wx;
    let dz = wx * uy - ux * wy;
    // from the axis (0, R, 0) + l u; velocity (0, Ṙ, 0) + l̇ u + l u̇
    let (fx, fy) = (0.0 + l * ux, k.radius.value + l * uy);
    let vx = (0.0 + ldot * ux) + l * dx;
    let vy = (k.radius.rate + ldot * uy) + l * dy;
    let vz = (0.0 + ldot * uz) + l * dz;
    let (rate, accel) = (k.slew.rate, k.slew.accel);
    NodeTerms {
        u: [ux, uy, uz],
        udot: [dx, dy, dz],
        from_axis: [fx, fy],
        applied: [
            rate * rate * fx + accel * fy + 2.0 * rate * vy,
            rate * rate * fy - accel * fx - 2.0 * rate * vx,
            -gravity,
        ],
        inertial: [vx + rate * -fy, vy + rate * fx, vz + rate * 0.0],
    }
}

impl NodeTerms {
    /// The payload's acceleration but the cable's pull, per unit mass
    /// (boom axes, m/s²), as [`dynamics::dynamics`] forms it: the applied
    /// acceleration less the drag's c v_in, plus the wind's force `wind`
    /// where the air loads the payload, less the trolley's (0, R̈, 0).
    #[inline(always)]
    fn pushed(&self, k: &Kinematics, drag: f64, wind: Option<V3>) -> V3 {
        let p = sub(self.applied, scale(drag, self.inertial));
        let p = wind.map_or(p, |e| add(p, e));
        sub(p, [0.0, k.radius.accel, 0.0])
    }

    /// [`NodeTerms::pushed`] as [`dynamics::spin_rate`] forms it: without
    /// drag in still air the applied acceleration as it is, else the
    /// wind's force (zero where the air does not load the payload) added.
    #[inline(always)]
    fn spin_pushed(&self, k: &Kinematics, drag: f64, air: &Air, wind: impl FnOnce() -> V3) -> V3 {
        match (drag == 0.0, air.loads()) {
            (true, false) => self.still_pushed::<false>(k, drag),
            (false, false) => self.still_pushed::<true>(k, drag),
            (_, true) => self.pushed(k, drag, Some(wind())),
        }
    }

    /// [`NodeTerms::spin_pushed`] in air that does not load the payload,
    /// `DRAG` saying whether the drag `drag` is not zero (a loop over the
    /// nodes then has no branch).
    #[inline(always)]
    fn still_pushed<const DRAG: bool>(&self, k: &Kinematics, drag: f64) -> V3 {
        if DRAG {
            self.pushed(k, drag, Some([0.0; 3]))
        } else {
            sub(self.applied, [0.0, k.radius.accel, 0.0])
        }
    }

    /// The cable's tension per unit mass, N/kg: u·p + l |u̇|² − l̈ for the
    /// pushed acceleration `p`.
    #[inline(always)]
    fn tension(&self, k: &Kinematics, p: V3) -> f64 {
        dot(self.u, p) + k.length.value * dot(self.udot, self.udot) - k.length.accel
    }

    /// Ω̇ = u × (p − 2 l̇ u̇ + `euler`) / l for the pushed acceleration `p`.
    #[inline(always)]
    fn spin_rate(&self, k: &Kinematics, p: V3, euler: Option<V3>) -> V3 {
        let q = sub(p, scale(2.0 * k.length.rate, self.udot));
        let q = euler.map_or(q, |e| add(q, e));
        over(cross(self.u, q), k.length.value)
    }
}

/// [`Air::force`] of `air` (which loads the payload) on the inertial
/// velocity `[ix, iy, iz]`, its wind in boom axes `wind` (x1, y1), m/s
/// (`None` in still air, where the force takes the velocity as is).
#[inline(always)]
fn air_force(air: &Air, wind: Option<(f64, f64)>, [ix, iy, iz]: [f64; 3]) -> [f64; 3] {
    let (rx, ry, rz) = match wind {
        None => (-ix, -iy, -iz),
        Some((bx, by)) => (bx - ix, by - iy, 0.0 - iz),
    };
    let c = air.coefficient * (rx * rx + ry * ry + rz * rz).sqrt();
    [c * rx, c * ry, c * rz]
}

/// The wind of `air` in boom axes at the slew angle `angle` (rad), where
/// it blows ([`air_force`]'s `wind`).
#[inline(always)]
fn wind_in_boom(air: &Air, angle: f64) -> Option<(f64, f64)> {
    (air.wind != [0.0, 0.0]).then(|| {
        let w = air.wind_in_boom(angle);
        (w.x, w.y)
    })
}

/// Where a system's kinematic components are: each unit vector (its
/// first component) with its spin's (u̇ = Ω × u), each angle with its
/// rate's (φ̇): what [`StageSystem::kinematic_rates`] and
/// [`StageSystem::kinematic_node_rates`] both read.
struct KinematicLayout {
    spins: &'static [(usize, usize)],
    turns: &'static [(usize, usize)],
}

impl KinematicLayout {
    /// The kinematic rates for the state `y` into `r`.
    #[inline(always)]
    fn rates<const N: usize>(&self, y: &[f64; N], r: &mut [f64; N]) {
        for &(u, w) in self.spins {
            put(r, u, vec3(y, w).cross(vec3(y, u)));
        }
        for &(angle, rate) in self.turns {
            r[angle] = y[rate];
        }
    }

    /// The kinematic rates at every node for the stages y0 + Z into `f`.
    #[inline(always)]
    fn node_rates<const N: usize>(&self, y0: &[f64; N], z: &Stages<N>, f: &mut Stages<N>) {
        for &(u, w) in self.spins {
            spin_columns(y0, z, f, u, w);
        }
        for &(angle, rate) in self.turns {
            turn_column(y0, z, f, angle, rate);
        }
    }
}

/// u̇ = Ω × u at every node, into `f[u..u + 3]`, for the unit vector at
/// components `u..u + 3` of the stages y0 + Z and its spin at `w..w + 3`
/// (glam's cross product: the same bits as [`DVec3::cross`]).
#[inline(always)]
fn spin_columns<const N: usize>(
    y0: &[f64; N],
    z: &Stages<N>,
    f: &mut Stages<N>,
    u: usize,
    w: usize,
) {
    for i in 0..S {
        let (ux, uy, uz) = (
            y0[u] + z[u][i],
            y0[u + 1] + z[u + 1][i],
            y0[u + 2] + z[u + 2][i],
        );
        let (wx, wy, wz) = (
            y0[w] + z[w][i],
            y0[w + 1] + z[w + 1][i],
            y0[w + 2] + z[w + 2][i],
        );
        f[u][i] = wy * uz - wz * uy;
        f[u + 1][i] = wz * ux - wx * uz;
        f[u + 2][i] = wx * uy - wy * ux;
    }
}

/// φ̇ at every node, into `f[angle]`, from the rate at component `rate` of
/// the stages y0 + Z.
#[inline(always)]
fn turn_column<const N: usize>(
    y0: &[f64; N],
    z: &Stages<N>,
    f: &mut Stages<N>,
    angle: usize,
    rate: usize,
) {
    for i in 0..S {
        f[angle][i] = y0[rate] + z[rate][i];
    }
}

/// A vector in scalars, boom axes: glam's [`DVec3`] arithmetic written out
/// in its order of operations (the same bits), for the node-parallel rates.
type V3 = [f64; 3];

#[inline(always)]
fn add(a: V3, b: V3) -> V3 {
    [a[0] + b[0], a[1] + b[1], a[2] + b[2]]
}

#[inline(always)]
fn sub(a: V3, b: V3) -> V3 {
    [a[0] - b[0], a[1] - b[1], a[2] - b[2]]
}

#[inline(always)]
fn scale(s: f64, a: V3) -> V3 {
    [s * a[0], s * a[1], s * a[2]]
}

#[inline(always)]
fn dot(a: V3, b: V3) -> f64 {
    a[0] * b[0] + a[1] * b[1] + a[2] * b[2]
}

#[inline(always)]
fn cross(a: V3, b: V3) -> V3 {
    [
        a[1] * b[2] - b[1] * a[2],
        a[2] * b[0] - b[2] * a[0],
        a[0] * b[1] - b[0] * a[1],
    ]
}

#[inline(always)]
fn over(a: V3, s: f64) -> V3 {
    [a[0] / s, a[1] / s, a[2] / s]
}

/// [`frames::applied_acceleration`] at ρ = `rho` moving at `v`.
///
/// [`frames::applied_acceleration`]: super::frames::applied_acceleration
#[inline(always)]
fn applied(gravity: f64, rate: f64, accel: f64, rho: V3, v: V3) -> V3 {
    [
        rate * rate * rho[0] + accel * rho[1] + 2.0 * rate * v[1],
        rate * rate * rho[1] - accel * rho[0] - 2.0 * rate * v[0],
        -gravity,
    ]
}

/// What [`hook_rates`] gives: the rates, and what the powers are made of.
struct HookRates {
    /// Ω̇1, Ω̇2 (rad/s²) and the slew's acceleration (rad/s²).
    spin: V3,
    rigging: V3,
    slew_accel: f64,
    /// The cable's tension per unit hook mass, m/s² (the hoist cable's per
    /// unit payload mass is μ times it).
    n1: f64,
    /// The payload from the axis (m), its inertial velocity (m/s) and the
    /// wind's force on it per unit mass (m/s²), boom axes.
    from_axis: V3,
    inertial_velocity: V3,
    wind: V3,
}

/// [`hook::HookDynamics`]' powers per unit payload mass (W/kg) and the
/// air's moment about the slewing axis per unit payload mass (m²/s²).
struct HookPowers {
    slew: f64,
    drag: f64,
    hoist: f64,
    trolley: f64,
    wind: f64,
    air_moment: f64,
}

impl HookRates {
    /// The powers of [`hook::hook_dynamics`] at the kinematics `k` (the
    /// rates' own) for the cable `u1`, with the hook ratio `mu` and the drag
    /// `drag` (1/s), in its order of operations (the same bits).
    #[inline(always)]
    fn powers(&self, k: &Kinematics, mu: f64, drag: f64, u1: V3) -> HookPowers {
        let hoist_tension = mu * self.n1;
        let cable_moment = -k.radius.value * hoist_tension * u1[0];
        let (v, w, rho) = (self.inertial_velocity, self.wind, self.from_axis);
        HookPowers {
            slew: -cable_moment * k.slew.rate,
            drag: -drag * dot(v, v),
            hoist: -hoist_tension * k.length.rate,
            trolley: -hoist_tension * k.radius.rate * u1[1],
            wind: dot(w, v),
            air_moment: rho[0] * (w[1] - drag * v[1]) - rho[1] * (w[0] - drag * v[0]),
        }
    }
}

/// The extras of a boom driven through its inertia at the slew rate `rate`
/// (rad/s): the drive's and the friction's work on the boom (their torques
/// (N·m); the cable's work on the payload and on the boom cancel), the
/// payload of mass `m` (kg)'s drag, hoist, trolley and wind powers per unit
/// mass (W/kg), and the torque on the boom with the air's moment (m²/s² per
/// unit mass): `[drag, hoist, trolley, wind, air_moment]`.
#[inline(always)]
fn driven_extras(
    m: f64,
    rate: f64,
    (drive, friction): (f64, f64),
    [drag, hoist, trolley, wind, air_moment]: [f64; 5],
) -> [f64; EXTRAS] {
    let mut e = [0.0; EXTRAS];
    e[1] = drive * rate;
    e[2] = friction * rate;
    e[3] = -m * drag;
    e[4] = m * hoist;
    e[5] = m * trolley;
    e[WIND] = m * wind;
    e[TORQUE] = drive - friction + m * air_moment;
    e
}

/// What [`hook::hook_dynamics`] gives the stage solver, in scalars in its
/// order of operations (the same bits): Ω̇1, Ω̇2, the slew's acceleration
/// and what the powers are made of ([`HookRates`]), at the kinematics `k`
/// for (u1, u2, Ω1, Ω2).
#[inline(always)]
#[allow(clippy::too_many_arguments)] // hook_dynamics' whole input
fn hook_rates(
    k: &Kinematics,
    gravity: f64,
    drag: f64,
    air: &Air,
    rig: &Rigging,
    [u1, u2, w1, w2]: [V3; 4],
    boom: Option<BoomLoad>,
) -> HookRates {
    let (l, lr, mu) = (k.length.value, rig.length, rig.hook_ratio);
    let (ldot, rate) = (k.length.rate, k.slew.rate);
    let accel = if boom.is_some() { 0.0 } else { k.slew.accel };
    let (u1dot, u2dot) = (cross(w1, u1), cross(w2, u2));
    let hook = add([0.0, k.radius.value, 0.0], scale(l, u1));
    let hook_velocity = add(
        add([0.0, k.radius.rate, 0.0], scale(ldot, u1)),
        scale(l, u1dot),
    );
    let from_axis = add(hook, scale(lr, u2));
    let velocity = add(hook_velocity, scale(lr, u2dot));
    let inertial_velocity = add(velocity, scale(rate, [-from_axis[1], from_axis[0], 0.0]));
    let wind = if air.loads() {
        air_force(air, wind_in_boom(air, k.slew.value), inertial_velocity)
    } else {
        [0.0; 3]
    };
    // The cable's own motion, shared by both masses.
    let carried = sub(
        add(
            add([0.0, k.radius.accel, 0.0], scale(k.length.accel, u1)),
            scale(2.0 * ldot, u1dot),
        ),
        scale(l * dot(u1dot, u1dot), u1),
    );
    let mut q_h = sub(applied(gravity, rate, accel, hook, hook_velocity), carried);
    let mut q_p = add(
        sub(
            add(
                sub(
                    applied(gravity, rate, accel, from_axis, velocity),
                    scale(drag, inertial_velocity),
                ),
                wind,
            ),
            carried,
        ),
        scale(lr * dot(u2dot, u2dot), u2),
    );
    let c12 = dot(u1, u2);
    let det = 1.0 + mu - c12 * c12;
    let tensions = |q_h: V3, q_p: V3| {
        let (s1, s2) = (dot(q_h, u1), dot(sub(q_p, q_h), u2));
        (((1.0 + mu) * s1 + c12 * s2) / det, (s2 + c12 * s1) / det)
    };
    let (mut n1, mut n2) = tensions(q_h, q_p);
    let r = k.radius.value;
    let slew_accel = match boom {
        None => accel,
        Some(b) => {
            let (e_h, e_p) = ([hook[1], -hook[0], 0.0], [from_axis[1], -from_axis[0], 0.0]);
            let (dn1, dn2) = tensions(e_h, e_p);
            let phi_ddot = (b.torque - mu * r * u1[0] * n1) / (b.inertia + mu * r * u1[0] * dn1);
            q_h = add(q_h, scale(phi_ddot, e_h));
            q_p = add(q_p, scale(phi_ddot, e_p));
            n1 += phi_ddot * dn1;
            n2 += phi_ddot * dn2;
            phi_ddot
        }
    };
    let spin = cross(u1, add(q_h, scale(n2, u2)));
    let rigging = cross(u2, add(sub(q_p, q_h), scale(n1, u1)));
    HookRates {
        spin: over(spin, l),
        rigging: over(rigging, lr),
        slew_accel,
        n1,
        from_axis,
        inertial_velocity,
        wind,
    }
}

impl Prescribed {
    /// u̇ = Ω × u of the state's layout.
    const LAYOUT: KinematicLayout = KinematicLayout {
        spins: &[(0, 3)],
        turns: &[],
    };
}

impl StageSystem<6> for Prescribed {
    const KINEMATIC: usize = 3;

    fn is_rate(c: usize) -> bool {
        c >= 3
    }

    #[inline]
    fn rates(&self, node: usize, y: &[f64; 6], r: &mut [f64; 6]) {
        let (u, w) = (vec3(y, 0), vec3(y, 3));
        put(r, 0, w.cross(u));
        put(
            r,
            3,
            dynamics::spin_rate(
                &self.nodes[node],
                self.gravity,
                self.drag,
                &self.air[node],
                u,
                w,
            ),
        );
    }

    fn extras(&self, node: usize, y: &[f64; 6]) -> [f64; EXTRAS] {
        let (u, w) = (vec3(y, 0), vec3(y, 3));
        let d = dynamics::dynamics(
            &self.nodes[node],
            self.gravity,
            self.drag,
            &self.air[node],
            u,
            w,
        );
        let m = self.mass;
        let mut e = [0.0; EXTRAS];
        e[0] = m * d.slew_power;
        e[3] = -m * d.drag_power;
        e[4] = m * d.hoist_power;
        e[5] = m * d.trolley_power;
        e[WIND] = m * d.wind_power;
        e
    }

    #[inline]
    fn kinematic_rates(&self, y: &[f64; 6], r: &mut [f64; 6]) {
        Self::LAYOUT.rates(y, r);
    }

    #[inline]
    fn kinematic_node_rates(&self, y0: &[f64; 6], z: &Stages<6>, f: &mut Stages<6>) {
        Self::LAYOUT.node_rates(y0, z, f);
    }

    /// [`dynamics::spin_rate`] at the four nodes side by side, written out
    /// in scalars in the same order of operations (the same bits), with
    /// the wind's turn into boom axes made once per step.
    #[inline]
    #[allow(clippy::needless_range_loop)] // i: the node, indexing nodes, air and f alike
    fn dynamic_rates(&self, y0: &[f64; 6], z: &Stages<6>, f: &mut Stages<6>) {
        if let Some(columns) = &self.still {
            if self.drag == 0.0 {
                self.still_rates::<false>(columns, y0, z, f);
            } else {
                self.still_rates::<true>(columns, y0, z, f);
            }
            return;
        }
        for i in 0..S {
            let n = self.node(i, y0, z);
            let k = &self.nodes[i];
            let p = n.spin_pushed(k, self.drag, &self.air[i], || {
                self.wind_force(i, n.inertial)
            });
            let rate = n.spin_rate(k, p, None);
            for c in 0..3 {
                f[3 + c][i] = rate[c];
            }
        }
    }

    /// [`Prescribed::extras`] (the powers of [`dynamics::dynamics`]) at the
    /// four nodes side by side, in scalars in the same order of operations
    /// (the same bits).
    #[inline]
    fn node_extras(&self, y0: &[f64; 6], z: &Stages<6>) -> [[f64; EXTRAS]; S] {
        match &self.still {
            // By column, in one loop over the nodes.
            Some(c) => {
                let mut e = [[0.0; EXTRAS]; S];
                for (i, e) in e.iter_mut().enumerate() {
                    let k = c.kinematics(i, c.rate[i], c.accel[i]);
                    let (u, w) = (stage3(y0, z, 0, i), stage3(y0, z, 3, i));
                    *e = self.extras_of(&node_terms(&k, self.gravity, u, w), &k, None);
                }
                e
            }
            None => at_nodes(|i| {
                let n = self.node(i, y0, z);
                let wind = self.air[i].loads().then(|| self.wind_force(i, n.inertial));
                self.extras_of(&n, &self.nodes[i], wind)
            }),
        }
    }

    fn start_rates(&self, y: &[f64; 6], r: &mut [f64; 6]) -> bool {
        let Some((k, air)) = &self.start else {
            return false;
        };
        let (u, w) = (vec3(y, 0), vec3(y, 3));
        put(r, 0, w.cross(u));
        put(
            r,
            3,
            dynamics::spin_rate(k, self.gravity, self.drag, air, u, w),
        );
        true
    }
}

/// A boom driven through its inertia at a step's nodes: what the driven
/// systems (with and without a hook block) share.
struct BoomNodes<'a> {
    /// The speed drive's reference rate at the nodes, rad/s.
    reference: [f64; S],
    driven: &'a Driven,
    /// The drive's stiffness λ, 1/s ([`super::params::Drive::stiffness`]).
    stiffness: f64,
}

impl<'a> BoomNodes<'a> {
    fn new(driven: &'a Driven, p: &Params, t: f64, h: f64) -> Self {
        BoomNodes {
            reference: std::array::from_fn(|i| driven.reference.state(t + C[i] * h).rate),
            driven,
            stiffness: driven.drive.stiffness(p.mass, p.radius),
        }
    }

    /// The node's kinematics `k` with the state's slew (φ, φ̇; φ̈ is the
    /// equations'), and the drive's and the friction's torques (N·m) for
    /// the speed loop's `integral`.
    #[inline]
    fn at(
        &self,
        mut k: Kinematics,
        node: usize,
        angle: f64,
        rate: f64,
        integral: f64,
    ) -> (Kinematics, f64, f64) {
        let dr = self.driven;
        k.slew = MoveState {
            value: angle,
            rate,
            accel: 0.0,
        };
        let drive = dr.drive_torque_at(self.reference[node], rate, integral);
        (k, drive, dr.friction_torque(rate))
    }

    /// The boom's rate (component `rate`) to 1/(h (1 + h λ)), λ the
    /// drive's stiffness: a motor or a speed loop turns its error into
    /// torque by a slope that can be large against J, and the ledger
    /// integrates that torque's work. The other rates (`c`) to 1/h.
    fn rate_floor(&self, c: usize, rate: usize, h: f64) -> f64 {
        if c == rate {
            1.0 / (h * (1.0 + h * self.stiffness))
        } else {
            1.0 / h
        }
    }
}

/// The crane with its boom driven through its inertia (eq 8) at a step's
/// nodes: the hoist and trolley prescribed, the slew the state's.
struct DrivenBoom<'a> {
    nodes: [Kinematics; S],
    air: [Air; S],
    boom: BoomNodes<'a>,
    gravity: f64,
    drag: f64,
    mass: f64,
    /// In air that loads no node (drag or none): the nodes' kinematics by
    /// column ([`DrivenBoom::still_rates`]).
    still: Option<Columns>,
}

impl<'a> DrivenBoom<'a> {
    /// The crane of `p` with its boom driven as `boom` says, at a step's
    /// `nodes` in their `air`.
    fn new(nodes: [Kinematics; S], air: [Air; S], boom: BoomNodes<'a>, p: &Params) -> Self {
        let still = air.iter().all(|a| !a.loads());
        DrivenBoom {
            still: still.then(|| Columns::of(&nodes)),
            nodes,
            air,
            boom,
            gravity: p.gravity,
            drag: p.drag,
            mass: p.mass,
        }
    }

    /// The drive's and the friction's torques (N·m) at each node for the
    /// stages y0 + Z.
    #[inline(always)]
    fn torques(&self, y0: &[f64; 9], z: &Stages<9>) -> [(f64, f64); S] {
        let dr = self.boom.driven;
        at_nodes(|i| {
            let (rate, integral) = (y0[7] + z[7][i], y0[8] + z[8][i]);
            let drive = dr.drive_torque_at(self.boom.reference[i], rate, integral);
            (drive, dr.friction_torque(rate))
        })
    }

    /// Ω̇ and φ̈ at a node of kinematics `k` (with the boom's slew) from its
    /// [`NodeTerms`] `n`, the pushed acceleration `p` and the net torque
    /// M_d − M_f (N·m): [`dynamics::Driven::rates`] in its order of
    /// operations (the same bits).
    #[inline(always)]
    fn boom_rates(&self, n: &NodeTerms, k: &Kinematics, p: V3, torque: f64) -> (V3, f64) {
        let dr = self.boom.driven;
        let (m, r, ux) = (dr.mass, k.radius.value, n.u[0]);
        let accel =
            (torque - m * r * ux * n.tension(k, p)) / (dr.drive.inertia + m * r * r * ux * ux);
        // φ̈ (ρ_y, −ρ_x, 0)
        let [fx, fy] = n.from_axis;
        let euler = scale(accel, [fy, -fx, 0.0]);
        (n.spin_rate(k, p, Some(euler)), accel)
    }

    /// [`StageSystem::dynamic_rates`] in air that loads no node: the
    /// torques first, then the kinematics by column, [`node_terms`],
    /// [`NodeTerms::still_pushed`] and [`DrivenBoom::boom_rates`] in one
    /// loop over the nodes without a branch (the same bits). `DRAG`: the
    /// drag is not zero.
    #[inline(always)]
    fn still_rates<const DRAG: bool>(
        &self,
        c: &Columns,
        y0: &[f64; 9],
        z: &Stages<9>,
        f: &mut Stages<9>,
    ) {
        let torques = self.torques(y0, z);
        for i in 0..S {
            let rate = y0[7] + z[7][i];
            let k = c.kinematics(i, rate, 0.0);
            let n = node_terms(&k, self.gravity, stage3(y0, z, 0, i), stage3(y0, z, 4, i));
            let p = n.still_pushed::<DRAG>(&k, self.drag);
            let (drive, friction) = torques[i];
            let (spin, accel) = self.boom_rates(&n, &k, p, drive - friction);
            for c in 0..3 {
                f[4 + c][i] = spin[c];
            }
            f[7][i] = accel;
            f[8][i] = self.boom.reference[i] - rate;
        }
    }

    /// [`StageSystem::extras`] in air that loads no node, in one loop over
    /// the nodes: [`dynamics::Driven::dynamics`]' tension and powers in its
    /// order of operations (the same bits; the still air's zero force
    /// booked as there).
    #[inline(always)]
    fn still_extras(&self, c: &Columns, y0: &[f64; 9], z: &Stages<9>) -> [[f64; EXTRAS]; S] {
        let dr = self.boom.driven;
        let torques = self.torques(y0, z);
        let (m, drag) = (self.mass, self.drag);
        let mut extras = [[0.0; EXTRAS]; S];
        for (i, e) in extras.iter_mut().enumerate() {
            let rate = y0[7] + z[7][i];
            let k = c.kinematics(i, rate, 0.0);
            let u = stage3(y0, z, 0, i);
            let n = node_terms(&k, self.gravity, u, stage3(y0, z, 4, i));
            let v = n.inertial;
            // Without the Euler term first, then φ̈'s share of the tension.
            let tension0 = n.tension(&k, n.pushed(&k, drag, None));
            let (drive, friction) = torques[i];
            let torque = drive - friction;
            let (r, ux) = (k.radius.value, u[0]);
            let accel = (torque - dr.mass * r * ux * tension0)
                / (dr.drive.inertia + dr.mass * r * r * ux * ux);
            let tension = tension0 + accel * r * ux;
            let [fx, fy] = n.from_axis;
            let air_moment = fx * (0.0 - drag * v[1]) - fy * (0.0 - drag * v[0]);
            *e = driven_extras(
                m,
                rate,
                (drive, friction),
                [
                    -drag * dot(v, v),
                    -tension * k.length.rate,
                    -tension * k.radius.rate * u[1],
                    dot([0.0; 3], v),
                    air_moment,
                ],
            );
        }
        extras
    }
    /// The equations at `node` for the state `y`: the dynamics, φ̈, and
    /// the drive's and the friction's torques.
    #[inline]
    fn evaluate(&self, node: usize, y: &[f64; 9]) -> (dynamics::Dynamics, f64, f64, f64) {
        let (u, angle, w, rate, integral) = (vec3(y, 0), y[3], vec3(y, 4), y[7], y[8]);
        let (k, drive, friction) = self.boom.at(self.nodes[node], node, angle, rate, integral);
        let air = &self.air[node];
        let (d, accel) =
            self.boom
                .driven
                .dynamics(drive - friction, &k, self.gravity, self.drag, air, u, w);
        (d, accel, drive, friction)
    }
}

impl DrivenBoom<'_> {
    /// u̇ = Ω × u and φ̇ of the state's layout.
    const LAYOUT: KinematicLayout = KinematicLayout {
        spins: &[(0, 4)],
        turns: &[(3, 7)],
    };
}

impl StageSystem<9> for DrivenBoom<'_> {
    const KINEMATIC: usize = 4;

    fn is_rate(c: usize) -> bool {
        (4..8).contains(&c)
    }

    fn rate_floor(&self, c: usize, h: f64) -> f64 {
        self.boom.rate_floor(c, 7, h)
    }

    #[inline]
    fn rates(&self, node: usize, y: &[f64; 9], r: &mut [f64; 9]) {
        let (u, angle, w, rate, integral) = (vec3(y, 0), y[3], vec3(y, 4), y[7], y[8]);
        let (k, drive, friction) = self.boom.at(self.nodes[node], node, angle, rate, integral);
        let air = &self.air[node];
        let (spin_rate, accel) =
            self.boom
                .driven
                .rates(drive - friction, &k, self.gravity, self.drag, air, u, w);
        put(r, 0, w.cross(u));
        r[3] = rate;
        put(r, 4, spin_rate);
        r[7] = accel;
        r[8] = self.boom.reference[node] - rate;
    }

    fn extras(&self, node: usize, y: &[f64; 9]) -> [f64; EXTRAS] {
        let rate = y[7];
        let (d, _, drive, friction) = self.evaluate(node, y);
        let powers = [
            d.drag_power,
            d.hoist_power,
            d.trolley_power,
            d.wind_power,
            d.air_moment(self.drag),
        ];
        driven_extras(self.mass, rate, (drive, friction), powers)
    }

    #[inline]
    fn node_extras(&self, y0: &[f64; 9], z: &Stages<9>) -> [[f64; EXTRAS]; S] {
        match &self.still {
            Some(columns) => self.still_extras(columns, y0, z),
            None => at_nodes(|i| {
                let y: [f64; 9] = std::array::from_fn(|c| y0[c] + z[c][i]);
                self.extras(i, &y)
            }),
        }
    }

    #[inline]
    fn kinematic_rates(&self, y: &[f64; 9], r: &mut [f64; 9]) {
        Self::LAYOUT.rates(y, r);
    }

    #[inline]
    fn kinematic_node_rates(&self, y0: &[f64; 9], z: &Stages<9>, f: &mut Stages<9>) {
        Self::LAYOUT.node_rates(y0, z, f);
    }

    /// [`dynamics::Driven::rates`] at the four nodes side by side, written
    /// out in scalars in the same order of operations (the same bits),
    /// with [`Prescribed`]'s node terms.
    #[inline]
    #[allow(clippy::needless_range_loop)] // i: the node, indexing nodes, air and f alike
    fn dynamic_rates(&self, y0: &[f64; 9], z: &Stages<9>, f: &mut Stages<9>) {
        if let Some(columns) = &self.still {
            if self.drag == 0.0 {
                self.still_rates::<false>(columns, y0, z, f);
            } else {
                self.still_rates::<true>(columns, y0, z, f);
            }
            return;
        }
        for i in 0..S {
            let y = |c: usize| y0[c] + z[c][i];
            let (angle, rate, integral) = (y(3), y(7), y(8));
            let (k, drive, friction) = self.boom.at(self.nodes[i], i, angle, rate, integral);
            let n = node_terms(&k, self.gravity, stage3(y0, z, 0, i), stage3(y0, z, 4, i));
            let air = &self.air[i];
            let p = n.spin_pushed(&k, self.drag, air, || {
                air_force(air, wind_in_boom(air, angle), n.inertial)
            });
            let (spin, accel) = self.boom_rates(&n, &k, p, drive - friction);
            for c in 0..3 {
                f[4 + c][i] = spin[c];
            }
            f[7][i] = accel;
            f[8][i] = self.boom.reference[i] - rate;
        }
    }
}

/// The hook block on a prescribed slew at a step's nodes.
struct HookPrescribed {
    nodes: [Kinematics; S],
    air: [Air; S],
    start: Option<(Kinematics, Air)>,
    rig: Rigging,
    gravity: f64,
    drag: f64,
    mass: f64,
}

impl HookPrescribed {
    /// [`hook_rates`] at node `i` for (u1, u2, Ω1, Ω2).
    #[inline(always)]
    fn node_rates(&self, i: usize, state: [V3; 4]) -> HookRates {
        let (k, air) = (&self.nodes[i], &self.air[i]);
        hook_rates(k, self.gravity, self.drag, air, &self.rig, state, None)
    }
}

/// The state (u1, u2, Ω1, Ω2) from a flat prescribed-hook array.
#[inline(always)]
fn hook_state(y: &[f64], spins: usize) -> HookState {
    HookState {
        cable: vec3(y, 0),
        rigging: vec3(y, 3),
        spin: vec3(y, spins),
        rigging_spin: vec3(y, spins + 3),
    }
}

impl HookPrescribed {
    /// u̇ = Ω × u of the state's layout.
    const LAYOUT: KinematicLayout = KinematicLayout {
        spins: &[(0, 6), (3, 9)],
        turns: &[],
    };
}

impl StageSystem<12> for HookPrescribed {
    const KINEMATIC: usize = 6;

    fn is_rate(c: usize) -> bool {
        c >= 6
    }

    #[inline]
    fn rates(&self, node: usize, y: &[f64; 12], r: &mut [f64; 12]) {
        let s = hook_state(y, 6);
        let d = hook::hook_dynamics(
            &self.nodes[node],
            self.gravity,
            self.drag,
            &self.air[node],
            &self.rig,
            &s,
            None,
        );
        put(r, 0, s.spin.cross(s.cable));
        put(r, 3, s.rigging_spin.cross(s.rigging));
        put(r, 6, d.spin_rate);
        put(r, 9, d.rigging_spin_rate);
    }

    fn extras(&self, node: usize, y: &[f64; 12]) -> [f64; EXTRAS] {
        let s = hook_state(y, 6);
        let d = hook::hook_dynamics(
            &self.nodes[node],
            self.gravity,
            self.drag,
            &self.air[node],
            &self.rig,
            &s,
            None,
        );
        let m = self.mass;
        let mut e = [0.0; EXTRAS];
        e[0] = m * d.slew_power;
        e[3] = -m * d.drag_power;
        e[4] = m * d.hoist_power;
        e[5] = m * d.trolley_power;
        e[WIND] = m * d.wind_power;
        e
    }

    /// [`HookPrescribed::extras`] from [`hook_rates`] (the same bits).
    #[inline]
    fn node_extras(&self, y0: &[f64; 12], z: &Stages<12>) -> [[f64; EXTRAS]; S] {
        let (m, mu, drag) = (self.mass, self.rig.hook_ratio, self.drag);
        at_nodes(|i| {
            let v = |c: usize| {
                [
                    y0[c] + z[c][i],
                    y0[c + 1] + z[c + 1][i],
                    y0[c + 2] + z[c + 2][i],
                ]
            };
            let u1 = v(0);
            let d = self.node_rates(i, [u1, v(3), v(6), v(9)]);
            let p = d.powers(&self.nodes[i], mu, drag, u1);
            let mut e = [0.0; EXTRAS];
            e[0] = m * p.slew;
            e[3] = -m * p.drag;
            e[4] = m * p.hoist;
            e[5] = m * p.trolley;
            e[WIND] = m * p.wind;
            e
        })
    }

    #[inline]
    fn kinematic_rates(&self, y: &[f64; 12], r: &mut [f64; 12]) {
        Self::LAYOUT.rates(y, r);
    }

    #[inline]
    fn kinematic_node_rates(&self, y0: &[f64; 12], z: &Stages<12>, f: &mut Stages<12>) {
        Self::LAYOUT.node_rates(y0, z, f);
    }

    /// [`hook::hook_dynamics`]' rates at the four nodes side by side
    /// ([`hook_rates`], the same bits).
    #[inline]
    #[allow(clippy::needless_range_loop)] // i: the node, indexing nodes, air and f alike
    fn dynamic_rates(&self, y0: &[f64; 12], z: &Stages<12>, f: &mut Stages<12>) {
        for i in 0..S {
            let v = |c: usize| {
                [
                    y0[c] + z[c][i],
                    y0[c + 1] + z[c + 1][i],
                    y0[c + 2] + z[c + 2][i],
                ]
            };
            let d = self.node_rates(i, [v(0), v(3), v(6), v(9)]);
            for c in 0..3 {
                f[6 + c][i] = d.spin[c];
                f[9 + c][i] = d.rigging[c];
            }
        }
    }

    fn start_rates(&self, y: &[f64; 12], r: &mut [f64; 12]) -> bool {
        let Some((k, air)) = &self.start else {
            return false;
        };
        let s = hook_state(y, 6);
        let d = hook::hook_dynamics(k, self.gravity, self.drag, air, &self.rig, &s, None);
        put(r, 0, s.spin.cross(s.cable));
        put(r, 3, s.rigging_spin.cross(s.rigging));
        put(r, 6, d.spin_rate);
        put(r, 9, d.rigging_spin_rate);
        true
    }
}

/// The hook block under a boom driven through its inertia, at a step's
/// nodes.
struct HookDriven<'a> {
    nodes: [Kinematics; S],
    air: [Air; S],
    rig: Rigging,
    boom: BoomNodes<'a>,
    gravity: f64,
    drag: f64,
    mass: f64,
}

impl HookDriven<'_> {
    /// The equations at `node` for `y`: the dynamics, and the drive's and
    /// the friction's torques.
    #[inline]
    fn evaluate(&self, node: usize, y: &[f64; 15]) -> (hook::HookDynamics, f64, f64) {
        let s = hook_state(y, 7);
        let (k, drive, friction) = self.boom.at(self.nodes[node], node, y[6], y[13], y[14]);
        let boom = BoomLoad {
            torque: (drive - friction) / self.mass,
            inertia: self.boom.driven.drive.inertia / self.mass,
        };
        let d = hook::hook_dynamics(
            &k,
            self.gravity,
            self.drag,
            &self.air[node],
            &self.rig,
            &s,
            Some(boom),
        );
        (d, drive, friction)
    }
}

impl HookDriven<'_> {
    /// [`hook_rates`] at node `i` for the boom's (φ, φ̇, ∫) = `boom` and
    /// (u1, u2, Ω1, Ω2): the node's kinematics with the boom's slew, the
    /// rates, and the drive's and the friction's torques (N·m).
    #[inline(always)]
    fn node_rates(
        &self,
        i: usize,
        [angle, rate, integral]: [f64; 3],
        state: [V3; 4],
    ) -> (Kinematics, HookRates, (f64, f64)) {
        let (k, drive, friction) = self.boom.at(self.nodes[i], i, angle, rate, integral);
        let boom = BoomLoad {
            torque: (drive - friction) / self.mass,
            inertia: self.boom.driven.drive.inertia / self.mass,
        };
        let (gravity, drag) = (self.gravity, self.drag);
        let d = hook_rates(
            &k,
            gravity,
            drag,
            &self.air[i],
            &self.rig,
            state,
            Some(boom),
        );
        (k, d, (drive, friction))
    }
}

impl HookDriven<'_> {
    /// u̇ = Ω × u and φ̇ of the state's layout.
    const LAYOUT: KinematicLayout = KinematicLayout {
        spins: &[(0, 7), (3, 10)],
        turns: &[(6, 13)],
    };
}

impl StageSystem<15> for HookDriven<'_> {
    const KINEMATIC: usize = 7;

    fn is_rate(c: usize) -> bool {
        (7..14).contains(&c)
    }

    fn rate_floor(&self, c: usize, h: f64) -> f64 {
        self.boom.rate_floor(c, 13, h)
    }

    #[inline]
    fn rates(&self, node: usize, y: &[f64; 15], r: &mut [f64; 15]) {
        let (d, _, _) = self.evaluate(node, y);
        self.kinematic_rates(y, r);
        put(r, 7, d.spin_rate);
        put(r, 10, d.rigging_spin_rate);
        r[13] = d.slew_accel;
        r[14] = self.boom.reference[node] - y[13];
    }

    fn extras(&self, node: usize, y: &[f64; 15]) -> [f64; EXTRAS] {
        let rate = y[13];
        let (d, drive, friction) = self.evaluate(node, y);
        let powers = [
            d.drag_power,
            d.hoist_power,
            d.trolley_power,
            d.wind_power,
            d.air_moment(self.drag),
        ];
        driven_extras(self.mass, rate, (drive, friction), powers)
    }

    /// [`HookDriven::extras`] from [`hook_rates`] (the same bits).
    #[inline]
    fn node_extras(&self, y0: &[f64; 15], z: &Stages<15>) -> [[f64; EXTRAS]; S] {
        let (m, mu, drag) = (self.mass, self.rig.hook_ratio, self.drag);
        at_nodes(|i| {
            let y = |c: usize| y0[c] + z[c][i];
            let v = |c: usize| [y(c), y(c + 1), y(c + 2)];
            let (u1, rate) = (v(0), y(13));
            let state = [u1, v(3), v(7), v(10)];
            let (k, d, (drive, friction)) = self.node_rates(i, [y(6), rate, y(14)], state);
            let p = d.powers(&k, mu, drag, u1);
            let powers = [p.drag, p.hoist, p.trolley, p.wind, p.air_moment];
            driven_extras(m, rate, (drive, friction), powers)
        })
    }

    #[inline]
    fn kinematic_rates(&self, y: &[f64; 15], r: &mut [f64; 15]) {
        Self::LAYOUT.rates(y, r);
    }

    #[inline]
    fn kinematic_node_rates(&self, y0: &[f64; 15], z: &Stages<15>, f: &mut Stages<15>) {
        Self::LAYOUT.node_rates(y0, z, f);
    }

    /// [`HookDriven::evaluate`]'s rates at the four nodes side by side
    /// ([`hook_rates`], the same bits).
    #[inline]
    #[allow(clippy::needless_range_loop)] // i: the node, indexing nodes, air and f alike
    fn dynamic_rates(&self, y0: &[f64; 15], z: &Stages<15>, f: &mut Stages<15>) {
        for i in 0..S {
            let y = |c: usize| y0[c] + z[c][i];
            let v = |c: usize| [y(c), y(c + 1), y(c + 2)];
            let rate = y(13);
            let (_, d, _) = self.node_rates(i, [y(6), rate, y(14)], [v(0), v(3), v(7), v(10)]);
            for c in 0..3 {
                f[7 + c][i] = d.spin[c];
                f[10 + c][i] = d.rigging[c];
            }
            f[13][i] = d.slew_accel;
            f[14][i] = self.boom.reference[i] - rate;
        }
    }
}

/// The stage solver of a run on the general step, for its kind of state.
// One per model, made once and never moved on a step: boxing the larger
// variant would only add an indirection to every step.
#[allow(clippy::large_enum_variant)]
#[derive(Debug, Clone)]
pub enum GeneralSolver {
    Prescribed(StageSolver<6>),
    Driven(StageSolver<9>),
    HookPrescribed(StageSolver<12>),
    HookDriven(StageSolver<15>),
}

impl GeneralSolver {
    /// The solver for a run with (`driven`) or without a driven boom, with
    /// (`hook`) or without a hook block.
    pub fn new(driven: bool, hook: bool) -> Self {
        match (driven, hook) {
            (true, false) => GeneralSolver::Driven(StageSolver::default()),
            (false, false) => GeneralSolver::Prescribed(StageSolver::default()),
            (true, true) => GeneralSolver::HookDriven(StageSolver::default()),
            (false, true) => GeneralSolver::HookPrescribed(StageSolver::default()),
        }
    }

    /// The next step starts at a corner of the motions
    /// ([`StageSolver::corner`]).
    pub fn corner(&mut self) {
        match self {
            GeneralSolver::Prescribed(s) => s.corner(),
            GeneralSolver::Driven(s) => s.corner(),
            GeneralSolver::HookPrescribed(s) => s.corner(),
            GeneralSolver::HookDriven(s) => s.corner(),
        }
    }

    /// Whether the next step starts at a corner: its system is given the
    /// rates at its start.
    fn at_corner(&self) -> bool {
        match self {
            GeneralSolver::Prescribed(s) => s.at_corner(),
            GeneralSolver::Driven(s) => s.at_corner(),
            GeneralSolver::HookPrescribed(s) => s.at_corner(),
            GeneralSolver::HookDriven(s) => s.at_corner(),
        }
    }

    /// Forgets the stage history.
    pub fn reset_predictor(&mut self) {
        match self {
            GeneralSolver::Prescribed(s) => s.reset_predictor(),
            GeneralSolver::Driven(s) => s.reset_predictor(),
            GeneralSolver::HookPrescribed(s) => s.reset_predictor(),
            GeneralSolver::HookDriven(s) => s.reset_predictor(),
        }
    }

    /// What the steps cost so far.
    pub fn counters(&self) -> super::stage_solver::Counters {
        match self {
            GeneralSolver::Prescribed(s) => s.counters(),
            GeneralSolver::Driven(s) => s.counters(),
            GeneralSolver::HookPrescribed(s) => s.counters(),
            GeneralSolver::HookDriven(s) => s.counters(),
        }
    }
}

/// What one general step gives.
#[derive(Debug, Clone, Copy, PartialEq)]
pub struct GeneralStepped {
    /// The state at the step's end.
    pub state: GeneralState,
    /// The work of each power over the step, J, in the order of [`super::Work`].
    pub work: [f64; LEDGER],
    /// The angular impulse of the external torques over the step, N·m·s.
    pub impulse: f64,
    /// The stage solver's [`super::stage_solver::Stepped::surprise`].
    pub surprise: Option<f64>,
}

/// The crane of a general step: its parameters, the motions it follows,
/// its boom's drive (if driven), its rigging (if it has a hook block) and
/// the wind.
pub struct Crane<'a> {
    pub params: &'a Params,
    pub motions: &'a Motions,
    pub driven: Option<&'a Driven>,
    pub rig: Option<Rigging>,
    pub air: &'a AirField,
}

/// One Gauss–Legendre step of size `h` from time `t` of the general
/// equations for the state `start` of `crane`; `None` if the stage equations
/// did not converge.
pub fn step(
    crane: &Crane,
    t: f64,
    h: f64,
    start: &GeneralState,
    solver: &mut GeneralSolver,
) -> Option<GeneralStepped> {
    let p = crane.params;
    // Every prescribed motion's acceleration is piecewise constant, and a
    // step never straddles one of its corners: the nodes' kinematics follow
    // from the midpoint's (one evaluation of the motions, not one a node).
    // (A sliver of a step, a rounding wide, whose midpoint is not inside
    // it: each node's own.)
    let t_mid = t + 0.5 * h;
    let mid = (t < t_mid && t_mid < t + h).then(|| crane.motions.at(t_mid));
    // The kinematics at `time`, `from_mid` (s) after the midpoint.
    let at = |from_mid: f64, time: f64| match mid {
        Some(m) => m.after(from_mid),
        None => crane.motions.at(time),
    };
    let nodes: [Kinematics; S] = at_nodes(|i| at((C[i] - 0.5) * h, t + C[i] * h));
    debug_assert!(
        h < 1e-9 * (1.0 + t.abs())
            || nodes.iter().enumerate().all(|(i, k)| {
                let direct = crane.motions.at(t + C[i] * h);
                let near = |a: &MoveState, b: &MoveState| {
                    let tol = |x: f64| 1e-9 * (1.0 + x.abs());
                    (a.value - b.value).abs() <= tol(b.value)
                        && (a.rate - b.rate).abs() <= tol(b.rate)
                        && (a.accel - b.accel).abs() <= tol(b.accel)
                };
                near(&k.slew, &direct.slew)
                    && near(&k.length, &direct.length)
                    && near(&k.radius, &direct.radius)
            }),
        "a general step from {t} s over {h} s straddles a corner of the motions"
    );
    let air: [Air; S] = at_nodes(|i| crane.air.at(t + C[i] * h));
    // A step from a corner: the rates' jump there is part of its guess.
    let corner = solver
        .at_corner()
        .then(|| (at(-0.5 * h, t), crane.air.at(t)));
    let done = |state: GeneralState, extras: &[f64; EXTRAS], surprise| GeneralStepped {
        state,
        work: std::array::from_fn(|i| extras[i]),
        impulse: extras[TORQUE],
        surprise,
    };
    let (u0, w0, b0) = (start.cable, start.spin, start.boom);
    let (r0, v0) = (start.rigging, start.rigging_spin);
    match (solver, crane.driven, crane.rig) {
        (GeneralSolver::Driven(solver), Some(driven), None) => {
            let sys = DrivenBoom::new(nodes, air, BoomNodes::new(driven, p, t, h), p);
            let y0 = [u0.x, u0.y, u0.z, b0[0], w0.x, w0.y, w0.z, b0[1], b0[2]];
            let s = solver.step(&sys, h, &y0)?;
            let y = &s.state;
            let state = GeneralState {
                cable: vec3(y, 0),
                spin: vec3(y, 4),
                boom: [y[3], y[7], y[8]],
                ..*start
            };
            Some(done(state, &s.extras, s.surprise))
        }
        (GeneralSolver::Prescribed(solver), None, None) => {
            let sys = Prescribed::new(nodes, air, corner, p);
            let y0 = [u0.x, u0.y, u0.z, w0.x, w0.y, w0.z];
            let s = solver.step(&sys, h, &y0)?;
            let state = GeneralState {
                cable: vec3(&s.state, 0),
                spin: vec3(&s.state, 3),
                ..*start
            };
            Some(done(state, &s.extras, s.surprise))
        }
        (GeneralSolver::HookPrescribed(solver), None, Some(rig)) => {
            let sys = HookPrescribed {
                nodes,
                air,
                start: corner,
                rig,
                gravity: p.gravity,
                drag: p.drag,
                mass: p.mass,
            };
            let y0 = [
                u0.x, u0.y, u0.z, r0.x, r0.y, r0.z, w0.x, w0.y, w0.z, v0.x, v0.y, v0.z,
            ];
            let s = solver.step(&sys, h, &y0)?;
            let hs = hook_state(&s.state, 6);
            let state = GeneralState {
                cable: hs.cable,
                spin: hs.spin,
                rigging: hs.rigging,
                rigging_spin: hs.rigging_spin,
                boom: b0,
            };
            Some(done(state, &s.extras, s.surprise))
        }
        (GeneralSolver::HookDriven(solver), Some(driven), Some(rig)) => {
            let sys = HookDriven {
                nodes,
                air,
                rig,
                boom: BoomNodes::new(driven, p, t, h),
                gravity: p.gravity,
                drag: p.drag,
                mass: p.mass,
            };
            let y0 = [
                u0.x, u0.y, u0.z, r0.x, r0.y, r0.z, b0[0], w0.x, w0.y, w0.z, v0.x, v0.y, v0.z,
                b0[1], b0[2],
            ];
            let s = solver.step(&sys, h, &y0)?;
            let y = &s.state;
            let hs = hook_state(y, 7);
            let state = GeneralState {
                cable: hs.cable,
                spin: hs.spin,
                rigging: hs.rigging,
                rigging_spin: hs.rigging_spin,
                boom: [y[6], y[13], y[14]],
            };
            Some(done(state, &s.extras, s.surprise))
        }
        // A solver made for another kind of run: never, by construction.
        _ => None,
    }
}

#[cfg(test)]
mod tests {
    use super::*;
    use crate::physics::params::{Drive, DriveKind};

    /// The node-parallel rates are [`dynamics::spin_rate`]'s (a driven
    /// boom's [`Driven::rates`], a hook block's [`hook::hook_dynamics`]')
    /// and the node-parallel extras [`dynamics::dynamics`]' powers, bit for
    /// bit: in still air, with drag, and in a wind (with a hoist, a trolley
    /// and a slew all moving).
    #[test]
    fn the_nodes_side_by_side_are_spin_rate_bit_for_bit() {
        let state = |a: f64, b: f64, c: f64| MoveState {
            value: a,
            rate: b,
            accel: c,
        };
        let nodes: [Kinematics; S] = std::array::from_fn(|i| {
            let t = i as f64 * 0.3;
            Kinematics {
                slew: state(0.4 + t, 0.1 - 0.02 * t, -0.03),
                length: state(12.0 - t, -0.2, 0.05 * t),
                radius: state(20.0 + 0.5 * t, 0.3, -0.1),
            }
        });
        let y0 = [0.1, -0.2, 0.97, 0.03, -0.05, 0.01];
        let z: Stages<6> =
            std::array::from_fn(|c| std::array::from_fn(|i| 1e-3 * (c as f64 - i as f64)));
        for (drag, air) in [
            (0.0, Air::STILL),
            (
                0.02,
                Air {
                    coefficient: 0.0,
                    wind: [0.0, 0.0],
                },
            ),
            (
                0.0,
                Air {
                    coefficient: 3e-3,
                    wind: [0.0, 0.0],
                },
            ),
            (
                0.01,
                Air {
                    coefficient: 3e-3,
                    wind: [-7.0, 2.5],
                },
            ),
        ] {
            let crane = Params {
                gravity: 9.81,
                drag,
                mass: 1.0,
                ..Params::paper()
            };
            let airs = [air; S];
            let sys = Prescribed::new(nodes, airs, None, &crane);
            assert_eq!(sys.still.is_some(), !air.loads());
            assert_side_by_side(&sys, &y0, &z, &format!("drag {drag}, {air:?}"));
            // The boom driven through its inertia by a motor, a speed loop
            // at and within its torque limit, with Coulomb friction.
            for (kind, limit, coulomb) in [
                (DriveKind::Motor, 0.0, 0.0),
                (DriveKind::Speed, 1e9, 0.0),
                (DriveKind::Speed, 2e3, 300.0),
            ] {
                let drive = Drive {
                    friction: 50.0,
                    coulomb,
                    torque_limit: if limit > 0.0 { limit } else { 1e4 },
                    ..Drive::new(kind, 3e4, 0.2)
                };
                let p = Params {
                    drive: Some(drive),
                    mass: 800.0,
                    ..Params::paper()
                };
                let motions = Motions::new(&p, crate::physics::shaper::Impulses::UNIT);
                let driven = Driven::new(&p, &motions).expect("a drive");
                let crane = Params {
                    gravity: 9.81,
                    drag,
                    ..p
                };
                let sys =
                    DrivenBoom::new(nodes, airs, BoomNodes::new(&driven, &p, 0.7, 0.25), &crane);
                assert_eq!(sys.still.is_some(), !air.loads());
                let y0 = [0.1, -0.2, 0.97, 0.4, 0.03, -0.05, 0.01, 0.09, 0.02];
                let z: Stages<9> =
                    std::array::from_fn(|c| std::array::from_fn(|i| 1e-3 * (c as f64 - i as f64)));
                assert_side_by_side(&sys, &y0, &z, &format!("{kind:?} drag {drag}, {air:?}"));
                // And with a hook block.
                let rig = Rigging {
                    length: 4.0,
                    hook_ratio: 0.3,
                };
                let sys = HookDriven {
                    nodes,
                    air: airs,
                    rig,
                    boom: BoomNodes::new(&driven, &p, 0.7, 0.25),
                    gravity: 9.81,
                    drag,
                    mass: p.mass,
                };
                let y0 = [
                    0.1, -0.2, 0.97, 0.05, 0.1, 0.99, 0.4, 0.03, -0.05, 0.01, -0.02, 0.04, 0.03,
                    0.09, 0.02,
                ];
                let z: Stages<15> =
                    std::array::from_fn(|c| std::array::from_fn(|i| 1e-3 * (c as f64 - i as f64)));
                let case = format!("hook, {kind:?} drag {drag}, {air:?}");
                assert_side_by_side(&sys, &y0, &z, &case);
            }
            let sys = HookPrescribed {
                nodes,
                air: airs,
                start: None,
                rig: Rigging {
                    length: 4.0,
                    hook_ratio: 0.3,
                },
                gravity: 9.81,
                drag,
                mass: 1.0,
            };
            let y0 = [
                0.1, -0.2, 0.97, 0.05, 0.1, 0.99, 0.03, -0.05, 0.01, -0.02, 0.04, 0.03,
            ];
            let z: Stages<12> =
                std::array::from_fn(|c| std::array::from_fn(|i| 1e-3 * (c as f64 - i as f64)));
            assert_side_by_side(&sys, &y0, &z, &format!("hook, drag {drag}, {air:?}"));
        }
    }

    /// `sys`'s node-parallel rates are its rates node by node, bit for bit.
    fn assert_side_by_side<const N: usize, Sys: StageSystem<N>>(
        sys: &Sys,
        y0: &[f64; N],
        z: &Stages<N>,
        case: &str,
    ) {
        let mut together = [[0.0; S]; N];
        sys.kinematic_node_rates(y0, z, &mut together);
        sys.dynamic_rates(y0, z, &mut together);
        // Every component node by node, from the rates at one node.
        let mut alone = [[0.0; S]; N];
        for i in 0..S {
            let y: [f64; N] = std::array::from_fn(|c| y0[c] + z[c][i]);
            let mut r = [0.0; N];
            sys.rates(i, &y, &mut r);
            for c in 0..N {
                alone[c][i] = r[c];
            }
        }
        let extras = sys.node_extras(y0, z);
        for (i, e) in extras.iter().enumerate() {
            let y: [f64; N] = std::array::from_fn(|c| y0[c] + z[c][i]);
            let alone = sys.extras(i, &y);
            assert_eq!(
                e.map(f64::to_bits),
                alone.map(f64::to_bits),
                "{case}: the extras at node {i}: {e:?} against {alone:?}"
            );
        }
        for c in 0..N {
            for i in 0..S {
                assert_eq!(
                    together[c][i].to_bits(),
                    alone[c][i].to_bits(),
                    "{case}: component {c} at node {i}: {} against {}",
                    together[c][i],
                    alone[c][i]
                );
            }
        }
    }
}
