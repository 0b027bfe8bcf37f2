//! Renderer settings fixed at construction, and what the adapter supports.

use super::targets::{COLOR_FORMAT, DEPTH_FORMAT};

/// Where the mesh is deformed.
#[derive(Clone, Copy, Debug, Default, PartialEq, Eq)]
pub enum DeformPath {
    /// In a compute pass where the device's limits allow one, else on the CPU.
    #[default]
    Auto,
    /// In a compute pass (an error where the device cannot).
    Gpu,
    /// On the CPU ([`crate::mesh::deform()`]), uploaded every frame: for devices without
    /// compute (eframe on GL asks for WebGL2 limits, which allow no storage buffers).
    Cpu,
}

/// Settings fixed for a renderer's lifetime.
#[derive(Clone, Copy, Debug, PartialEq, Eq)]
pub struct RendererOptions {
    /// Multisample count of the colour and depth targets: 1 (off) or 4. Use
    /// [`RendererOptions::for_adapter`] to get 4 where the adapter supports it.
    pub sample_count: u32,
    /// Where to deform.
    pub deform: DeformPath,
}

impl Default for RendererOptions {
    /// No multisampling (valid on every device), deformation where the device allows.
    fn default() -> Self {
        Self {
            sample_count: 1,
            deform: DeformPath::Auto,
        }
    }
}

impl RendererOptions {
    /// The best options `adapter` supports for a `device` opened on it: 4× MSAA where both
    /// target formats can be multisampled 4× and the colour format resolved, else 1.
    ///
    /// wgpu validates textures against the adapter's own format features only when the
    /// device has `TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES` or is downlevel, and against
    /// WebGPU's guaranteed ones otherwise, so this asks the same question wgpu will.
    pub fn for_adapter(adapter: &wgpu::Adapter, device: &wgpu::Device) -> Self {
        let adapter_specific = device
            .features()
            .contains(wgpu::Features::TEXTURE_ADAPTER_SPECIFIC_FORMAT_FEATURES)
            || !adapter
                .get_downlevel_capabilities()
                .flags
                .contains(wgpu::DownlevelFlags::WEBGPU_TEXTURE_FORMAT_SUPPORT);
        let features = |format: wgpu::TextureFormat| {
            if adapter_specific {
                adapter.get_texture_format_features(format)
            } else {
                format.guaranteed_format_features(device.features())
            }
        };
        let color = features(COLOR_FORMAT);
        let depth = features(DEPTH_FORMAT);
        let msaa = color.flags.sample_count_supported(4)
            && color
                .flags
                .contains(wgpu::TextureFormatFeatureFlags::MULTISAMPLE_RESOLVE)
            && depth.flags.sample_count_supported(4);
        Self {
            sample_count: if msaa { 4 } else { 1 },
            deform: DeformPath::Auto,
        }
    }
}
