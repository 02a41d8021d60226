//! The servo: command → first-order lag → rate limit → angle limit, per fixed step.

/// Limits and dynamics of one actuator (SI, radians).
#[derive(Debug, Clone, Copy, PartialEq, serde::Serialize)]
pub struct ServoLimits {
    /// Lowest angle \[rad\].
    pub min_rad: f64,
    /// Highest angle \[rad\].
    pub max_rad: f64,
    /// Largest |rate| \[rad/s\] (`f64::INFINITY` for none).
    pub rate_rad_s: f64,
    /// Time constant T_a of the first-order lag \[s\] (0 = no lag).
    pub time_constant_s: f64,
    /// Neutral angle \[rad\]: the angle at rest and under a zero demand.
    pub bias_rad: f64,
}

/// One actuator's servo state, advanced once per simulation step.
///
/// Per step of length h with the command δ_c held (zero-order hold), in this order:
/// 1. exact first-order lag `δ_lag = δ_c + (δ − δ_c) e^{−h/T_a}` (the exact solution of
///    `T_a δ' = δ_c − δ` over the step; `δ_lag = δ_c` when T_a = 0);
/// 2. rate limit on the step: `Δ = clamp(δ_lag − δ, ±ṙ_max h)`;
/// 3. angle limit: `δ ← clamp(δ + Δ, δ_min, δ_max)`.
///
/// The rate limit acts on the mean rate over the step. Flags: `at_rate_limit` when step 2
/// clipped, `at_angle_limit` when step 3 clipped (the unconstrained angle lay beyond a limit).
/// By construction the angle never leaves `[δ_min, δ_max]` and `|Δ| ≤ ṙ_max h` exactly
/// (property test `servo_never_exceeds_its_limits`).
#[derive(Debug, Clone, PartialEq)]
pub struct Servo {
    limits: ServoLimits,
    angle_rad: f64,
    /// Angle before the last step and that step's length (the rate is formed on demand:
    /// no division per step).
    prev_angle_rad: f64,
    last_dt: f64,
    command_rad: f64,
    at_angle_limit: bool,
    at_rate_limit: bool,
    cached_dt: f64,
    cached_decay: f64,
    cached_mean: f64,
}

impl Servo {
    /// A servo at rest at its bias angle (clamped into its range).
    pub fn new(limits: ServoLimits) -> Self {
        let rest = limits.bias_rad.clamp(limits.min_rad, limits.max_rad);
        Self {
            limits,
            angle_rad: rest,
            prev_angle_rad: rest,
            last_dt: 0.0,
            command_rad: rest,
            at_angle_limit: false,
            at_rate_limit: false,
            cached_dt: f64::NAN,
            cached_decay: 0.0,
            cached_mean: 0.0,
        }
    }

    /// Move the neutral angle to `bias_rad` (the angle a zero demand commands from the next
    /// update on), keeping the state. The caller checks that it lies in the angle range.
    pub fn set_bias_rad(&mut self, bias_rad: f64) {
        self.limits.bias_rad = bias_rad;
    }

    /// Back to rest at the bias angle.
    pub fn reset(&mut self) {
        *self = Self::new(self.limits);
    }

    /// Advance one step of `dt` \[s\] with absolute command `command_rad` held.
    #[inline(always)]
    pub fn update(&mut self, command_rad: f64, dt: f64) {
        // Non-finite commands are treated as "hold the bias" rather than poisoning the state.
        let cmd = if command_rad.is_finite() {
            command_rad
        } else {
            self.limits.bias_rad
        };
        self.command_rad = cmd;
        if dt.to_bits() != self.cached_dt.to_bits() {
            self.cached_dt = dt;
            self.cached_decay = if self.limits.time_constant_s > 0.0 {
                (-dt / self.limits.time_constant_s).exp()
            } else {
                0.0
            };
            // Mean of e^{−τ/T_a} over the step: (T_a/h)(1 − e^{−h/T_a}).
            self.cached_mean = if self.limits.time_constant_s > 0.0 && dt > 0.0 {
                self.limits.time_constant_s / dt * (1.0 - self.cached_decay)
            } else {
                0.0
            };
        }
        let lagged = cmd + (self.angle_rad - cmd) * self.cached_decay;
        let max_step = self.limits.rate_rad_s * dt;
        let want = lagged - self.angle_rad;
        let step = want.clamp(-max_step, max_step);
        self.at_rate_limit = want.abs() > max_step;
        let free = self.angle_rad + step;
        let new = free.clamp(self.limits.min_rad, self.limits.max_rad);
        self.at_angle_limit = free > self.limits.max_rad || free < self.limits.min_rad;
        self.prev_angle_rad = self.angle_rad;
        self.last_dt = dt;
        self.angle_rad = new;
    }

    /// Advance one step like [`Servo::update`] and return the **mean angle over the step**
    /// \[rad\]: when no limit acted, the exact mean of the lag solution,
    /// `δ_c + (δ_0 − δ_c)(T_a/h)(1 − e^{−h/T_a})`; when the rate or angle limit acted, the mean
    /// of the end angles `(δ_0 + δ_1)/2` (exact for a rate-limited ramp). A force proportional
    /// to the angle, held at this value over the step, has the exact impulse of the continuous
    /// servo path in the unsaturated case (second order in h otherwise), and the command acts
    /// within the step it is given in.
    #[inline(always)]
    pub fn update_mean(&mut self, command_rad: f64, dt: f64) -> f64 {
        let start = self.angle_rad;
        self.update(command_rad, dt);
        if self.at_rate_limit || self.at_angle_limit {
            0.5 * (start + self.angle_rad)
        } else {
            let c = self.command_rad;
            c + (start - c) * self.cached_mean
        }
    }

    /// Actual angle δ \[rad\].
    #[inline]
    pub fn angle_rad(&self) -> f64 {
        self.angle_rad
    }

    /// Mean rate over the last step \[rad/s\].
    #[inline]
    pub fn rate_rad_s(&self) -> f64 {
        if self.last_dt > 0.0 {
            (self.angle_rad - self.prev_angle_rad) / self.last_dt
        } else {
            0.0
        }
    }

    /// Last absolute command \[rad\].
    #[inline]
    pub fn command_rad(&self) -> f64 {
        self.command_rad
    }

    /// True when the angle limit clipped the last step.
    #[inline]
    pub fn at_angle_limit(&self) -> bool {
        self.at_angle_limit
    }

    /// True when the rate limit clipped the last step.
    #[inline]
    pub fn at_rate_limit(&self) -> bool {
        self.at_rate_limit
    }

    /// The limits.
    pub fn limits(&self) -> &ServoLimits {
        &self.limits
    }

    /// Take the whole state of `other` (same limits assumed: the closed loop's twins), field by
    /// field.
    #[inline(always)]
    pub fn copy_state_from(&mut self, other: &Servo) {
        self.angle_rad = other.angle_rad;
        self.prev_angle_rad = other.prev_angle_rad;
        self.last_dt = other.last_dt;
        self.command_rad = other.command_rad;
        self.at_angle_limit = other.at_angle_limit;
        self.at_rate_limit = other.at_rate_limit;
        self.cached_dt = other.cached_dt;
        self.cached_decay = other.cached_decay;
        self.cached_mean = other.cached_mean;
    }

    /// True when the two servos agree bit for bit in every field (limits, state and the
    /// step cache): then the same command and step move both to the same state again.
    pub fn same_bits(&self, other: &Servo) -> bool {
        let (a, b) = (&self.limits, &other.limits);
        let f = |x: f64, y: f64| x.to_bits() == y.to_bits();
        f(a.min_rad, b.min_rad)
            && f(a.max_rad, b.max_rad)
            && f(a.rate_rad_s, b.rate_rad_s)
            && f(a.time_constant_s, b.time_constant_s)
            && f(a.bias_rad, b.bias_rad)
            && f(self.angle_rad, other.angle_rad)
            && f(self.prev_angle_rad, other.prev_angle_rad)
            && f(self.last_dt, other.last_dt)
            && f(self.command_rad, other.command_rad)
            && self.at_angle_limit == other.at_angle_limit
            && self.at_rate_limit == other.at_rate_limit
            && f(self.cached_dt, other.cached_dt)
            && f(self.cached_decay, other.cached_decay)
            && f(self.cached_mean, other.cached_mean)
    }
}
