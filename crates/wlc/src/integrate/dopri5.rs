//! The Dormand–Prince 5(4) pair and its 4th-order continuous extension (Hairer, Nørsett &
//! Wanner, *Solving ODEs I*, Table II.5.2 and Hairer's DOPRI5 `contd5`), in the same
//! `(stage, coefficient)` form as [`super::dop853`].

/// Stage s is evaluated at `u + h Σ a_sj k_j` over the listed `(j, a_sj)`.
pub(super) const STAGE_1: ([usize; 1], [f64; 1]) = ([0], [1.0 / 5.0]);
pub(super) const STAGE_2: ([usize; 2], [f64; 2]) = ([0, 1], [3.0 / 40.0, 9.0 / 40.0]);
pub(super) const STAGE_3: ([usize; 3], [f64; 3]) =
    ([0, 1, 2], [44.0 / 45.0, -56.0 / 15.0, 32.0 / 9.0]);
pub(super) const STAGE_4: ([usize; 4], [f64; 4]) = (
    [0, 1, 2, 3],
    [
        19372.0 / 6561.0,
        -25360.0 / 2187.0,
        64448.0 / 6561.0,
        -212.0 / 729.0,
    ],
);
pub(super) const STAGE_5: ([usize; 5], [f64; 5]) = (
    [0, 1, 2, 3, 4],
    [
        9017.0 / 3168.0,
        -355.0 / 33.0,
        46732.0 / 5247.0,
        49.0 / 176.0,
        -5103.0 / 18656.0,
    ],
);
/// The 5th-order weights: the new point, whose derivative is stage 6 (first same as last).
pub(super) const WEIGHTS: ([usize; 5], [f64; 5]) = (
    [0, 2, 3, 4, 5],
    [
        35.0 / 384.0,
        500.0 / 1113.0,
        125.0 / 192.0,
        -2187.0 / 6784.0,
        11.0 / 84.0,
    ],
);
/// 5th-order weights minus the embedded 4th-order ones.
pub(super) const ERROR: ([usize; 6], [f64; 6]) = (
    [0, 2, 3, 4, 5, 6],
    [
        71.0 / 57600.0,
        -71.0 / 16695.0,
        71.0 / 1920.0,
        -17253.0 / 339200.0,
        22.0 / 525.0,
        -1.0 / 40.0,
    ],
);
/// The last coefficient vector of the dense-output polynomial.
pub(super) const DENSE_4: ([usize; 6], [f64; 6]) = (
    [0, 2, 3, 4, 5, 6],
    [
        -12715105075.0 / 11282082432.0,
        87487479700.0 / 32700410799.0,
        -10690763975.0 / 1880347072.0,
        701980252875.0 / 199316789632.0,
        -1453857185.0 / 822651844.0,
        69997945.0 / 29380423.0,
    ],
);
