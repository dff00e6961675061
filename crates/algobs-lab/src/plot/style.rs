//! The one table of line styles: one colour per estimator (and for the truth, the reference,
//! the measurement, limits) across every figure algobs draws.

use plotters::style::RGBColor;

/// What a line is; its style comes from [`Role::style`].
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub enum Role {
    /// The simulator's true value (dashed, underneath).
    Truth,
    /// A reference trajectory (dashed, underneath).
    Reference,
    /// A measured signal (position, input).
    Measured,
    /// The backward difference (Simulink's Derivative block).
    BackwardDifference,
    /// The paper's algebraic observer.
    Algebraic,
    /// The finite-memory (sliding-window) observer.
    FiniteMemory,
    /// The growing-window observer.
    GrowingWindow,
    /// The Kalman filter baseline.
    Kalman,
    /// The Jacobi differentiator baseline.
    Jacobi,
    /// An identified model's output (friction from identified parameters).
    Identified,
    /// A limit (amplifier saturation): thin dashed grey.
    Limit,
}

/// How a [`Role`] is drawn.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct LineStyle {
    /// Colour.
    pub color: RGBColor,
    /// Stroke width on the 1800-px-wide canvas.
    pub width: u32,
    /// Dashed (the truth, references, limits).
    pub dashed: bool,
}

/// The table: role, colour (Okabe-Ito, readable by colour-blind readers), width, dashed.
pub const STYLES: [(Role, LineStyle); 11] = {
    const fn s(r: u8, g: u8, b: u8, width: u32, dashed: bool) -> LineStyle {
        LineStyle {
            color: RGBColor(r, g, b),
            width,
            dashed,
        }
    }
    [
        (Role::Truth, s(0, 0, 0, 3, true)),
        (Role::Reference, s(0, 0, 0, 3, true)),
        (Role::Measured, s(80, 80, 80, 3, false)),
        (Role::BackwardDifference, s(213, 94, 0, 2, false)),
        (Role::Algebraic, s(0, 114, 178, 3, false)),
        (Role::FiniteMemory, s(0, 158, 115, 3, false)),
        (Role::GrowingWindow, s(204, 121, 167, 3, false)),
        (Role::Kalman, s(230, 159, 0, 3, false)),
        (Role::Jacobi, s(86, 180, 233, 3, false)),
        (Role::Identified, s(120, 94, 240, 3, false)),
        (Role::Limit, s(150, 150, 150, 2, true)),
    ]
};

impl Role {
    /// The role's style, from [`STYLES`].
    pub fn style(self) -> LineStyle {
        STYLES
            .iter()
            .find(|(r, _)| *r == self)
            .map(|(_, s)| *s)
            .expect("every role is in the table")
    }

    /// The role of an estimator named as `compare` names it.
    pub fn of_estimator(name: &str) -> Role {
        let n = name.to_ascii_lowercase();
        if n.starts_with("finite") {
            Role::FiniteMemory
        } else if n.starts_with("growing") {
            Role::GrowingWindow
        } else if n.contains("algebraic") {
            Role::Algebraic
        } else if n.starts_with("kalman") {
            Role::Kalman
        } else if n.starts_with("jacobi") {
            Role::Jacobi
        } else if n.starts_with("backward") {
            Role::BackwardDifference
        } else {
            Role::Measured
        }
    }
}
