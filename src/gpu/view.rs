//! What to draw: the per-frame display switches.

/// Display switches for one render. Cheap to change every frame.
#[derive(Clone, Copy, Debug, PartialEq)]
pub struct ViewOptions {
    /// Draw the triangle edges over the surface.
    pub wireframe: bool,
    /// Colour the surface by how far the shapes moved each vertex (`|Σ w Δp|`), to show
    /// where the correctives act, instead of by the material's base colour.
    pub heatmap: bool,
    /// Draw the skeleton on top: a line from each joint to its parent joint, a dot per joint.
    pub skeleton: bool,
    /// The displacement shown as full red by the heat map, in mesh units; `None` uses the
    /// largest single delta of any shape in the asset.
    pub heat_scale: Option<f32>,
    /// Background colour, linear RGB.
    pub background: [f32; 3],
    /// Side of a joint dot in pixels.
    pub joint_size: f32,
}

impl Default for ViewOptions {
    /// Shaded surface only, on a neutral dark grey.
    fn default() -> Self {
        Self {
            wireframe: false,
            heatmap: false,
            skeleton: false,
            heat_scale: None,
            background: [0.035, 0.04, 0.05],
            joint_size: 7.0,
        }
    }
}
