//! The paper's two block diagrams, drawn: Fig. 5 (the observers' implementation) and Fig. 8
//! (the PD loop closed on the observer), as SVG in the figures' size and font.

use crate::paper::PaperConfig;

const FONT: &str = "DejaVu Sans, sans-serif";

struct Svg(String);

impl Svg {
    fn new(h: u32) -> Self {
        Svg(format!(
            "<svg width=\"1800\" height=\"{h}\" viewBox=\"0 0 1800 {h}\" xmlns=\"http://www.w3.org/2000/svg\">\
             <defs><marker id=\"arr\" viewBox=\"0 0 10 10\" refX=\"10\" refY=\"5\" markerWidth=\"9\" markerHeight=\"9\" orient=\"auto\">\
             <path d=\"M0,0 L10,5 L0,10 z\" fill=\"#000\"/></marker></defs>\
             <rect x=\"0\" y=\"0\" width=\"1800\" height=\"{h}\" fill=\"#fff\"/>"
        ))
    }

    fn text(&mut self, x: i32, y: i32, size: u32, anchor: &str, s: &str) {
        self.0 += &format!(
            "<text x=\"{x}\" y=\"{y}\" font-family=\"{FONT}\" font-size=\"{size}\" text-anchor=\"{anchor}\" fill=\"#000\">{s}</text>"
        );
    }

    /// A block centred on `(cx, cy)` with lines of text.
    fn block(&mut self, cx: i32, cy: i32, w: i32, h: i32, lines: &[&str]) {
        self.0 += &format!(
            "<rect x=\"{}\" y=\"{}\" width=\"{w}\" height=\"{h}\" rx=\"8\" fill=\"#f4f8fc\" stroke=\"#000\" stroke-width=\"3\"/>",
            cx - w / 2,
            cy - h / 2
        );
        let n = lines.len() as i32;
        for (i, l) in lines.iter().enumerate() {
            let y = cy + 10 + (2 * i as i32 - (n - 1)) * 18;
            self.text(cx, y, 26, "middle", l);
        }
    }

    /// A summing junction at `(cx, cy)`.
    fn sum(&mut self, cx: i32, cy: i32) {
        self.0 += &format!(
            "<circle cx=\"{cx}\" cy=\"{cy}\" r=\"22\" fill=\"#fff\" stroke=\"#000\" stroke-width=\"3\"/>\
             <path d=\"M{} {cy} H{} M{cx} {} V{}\" stroke=\"#000\" stroke-width=\"2\"/>",
            cx - 10,
            cx + 10,
            cy - 10,
            cy + 10
        );
    }

    /// An arrow along `points`, with a label near its middle.
    fn arrow(&mut self, points: &[(i32, i32)], label: &str, dy: i32) {
        let d: Vec<String> = points.iter().map(|(x, y)| format!("{x},{y}")).collect();
        self.0 += &format!(
            "<polyline points=\"{}\" fill=\"none\" stroke=\"#000\" stroke-width=\"3\" marker-end=\"url(#arr)\"/>",
            d.join(" ")
        );
        if !label.is_empty() {
            let (a, b) = (
                points[points.len() / 2 - usize::from(points.len() % 2 == 0)],
                points[points.len() / 2],
            );
            self.text((a.0 + b.0) / 2, (a.1 + b.1) / 2 + dy, 26, "middle", label);
        }
    }

    fn done(self) -> String {
        self.0 + "</svg>"
    }
}

/// Fig. 5: the signals that reach the observers, the integrals they are made of, the states,
/// and the Coulomb estimate built on them.
pub fn observer_scheme(c: &PaperConfig) -> String {
    let mut s = Svg::new(520);
    s.text(24, 44, 30, "start", &format!("Open loop · motor θ̈ + B θ̇ + Γ = A V with A = {}, B = {}, Γ = μ sign(θ̇), μ = {} · samples at {}", c.a, c.b, c.mu, crate::paper::rate(c.rate())));
    s.block(260, 200, 300, 110, &["DC motor and", "amplifier"]);
    s.arrow(&[(30, 200), (110, 200)], "V", -16);
    s.sum(520, 200);
    s.arrow(&[(410, 200), (498, 200)], "θ", -16);
    s.arrow(&[(520, 110), (520, 178)], "", 0);
    s.text(520, 96, 24, "middle", "position noise");
    s.block(
        830,
        200,
        380,
        150,
        &[
            "iterated integrals",
            "of tᵏ θₘ and tᵏ V",
            "(eqs. 13, 15; no",
            "differentiation)",
        ],
    );
    s.arrow(&[(542, 200), (640, 200)], "θₘ", -16);
    s.arrow(&[(70, 200), (70, 440), (1520, 440), (1520, 275)], "V", -16);
    s.arrow(&[(830, 440), (830, 275)], "", 0);
    s.block(
        1240,
        200,
        300,
        150,
        &["divide by t³", "(from t = 0.05 s):", "θ̇ₑ, θ̈ₑ"],
    );
    s.arrow(&[(1020, 200), (1090, 200)], "", 0);
    s.block(
        1590,
        200,
        300,
        150,
        &["Coulomb estimate", "eq. (21): μₑ = A V", "− θ̈ₑ − B θ̇ₑ"],
    );
    s.arrow(&[(1390, 200), (1440, 200)], "", 0);
    s.arrow(&[(1240, 275), (1240, 350)], "", 0);
    s.text(1240, 385, 26, "middle", "θ̇ₑ, θ̈ₑ (Figs. 3, 4)");
    s.arrow(&[(1680, 275), (1680, 350)], "", 0);
    s.text(1680, 385, 26, "middle", "μₑ (Figs. 6, 7)");
    s.done()
}

/// Fig. 8: the PD loop with Coulomb compensation, closed on the observer's velocity.
pub fn closed_loop_scheme(c: &PaperConfig, kp: f64, kv: f64) -> String {
    let mut s = Svg::new(560);
    s.text(24, 44, 30, "start", &format!("Closed loop · both poles at −{} s⁻¹: kp = {kp:.2}, kv = {kv:.3} · amplifier limit ±10 V", c.pole));
    s.arrow(&[(20, 200), (128, 200)], "θ*, θ̇*", -16);
    s.sum(150, 200);
    s.block(390, 200, 380, 130, &["PD: kp (θ* − θₘ)", "+ kv (θ̇* − θ̇ₑ)"]);
    s.arrow(&[(172, 200), (200, 200)], "", 0);
    s.sum(700, 200);
    s.arrow(&[(580, 200), (678, 200)], "V_pd", -16);
    s.block(700, 340, 330, 90, &["(μ/A) sign(θ̇ₑ)"]);
    s.arrow(&[(700, 295), (700, 222)], "", 0);
    s.block(930, 200, 220, 100, &["saturation", "±10 V"]);
    s.arrow(&[(722, 200), (820, 200)], "", 0);
    s.block(1250, 200, 300, 110, &["DC motor", "A / (s (s + B)), Γ"]);
    s.arrow(&[(1040, 200), (1100, 200)], "V", -16);
    s.sum(1520, 200);
    s.arrow(&[(1400, 200), (1498, 200)], "θ", -16);
    s.arrow(&[(1520, 110), (1520, 178)], "", 0);
    s.text(1520, 96, 24, "middle", "position noise");
    s.arrow(&[(1542, 200), (1760, 200)], "θₘ (Figs. 9-14)", -16);
    s.block(1250, 470, 340, 100, &["algebraic observer", "(Fig. 5)"]);
    // (The labels of the bent arrows sit on their horizontal runs, clear of the vertical ones.)
    s.arrow(&[(1660, 200), (1660, 470), (1420, 470)], "", 0);
    s.text(1590, 454, 26, "middle", "θₘ");
    s.arrow(&[(1080, 470), (390, 470), (390, 265)], "", 0);
    s.text(470, 454, 26, "middle", "θ̇ₑ");
    s.arrow(&[(920, 470), (920, 340), (867, 340)], "", 0);
    s.arrow(&[(1070, 200), (1070, 380), (1180, 380), (1180, 420)], "", 0);
    s.arrow(
        &[(1660, 470), (1660, 530), (150, 530), (150, 222)],
        "− θₘ",
        -16,
    );
    s.done()
}
