//! Small device helpers: error scopes as `Result`s, limit-checked buffers, read-back.

use std::sync::mpsc;

use wgpu::util::DeviceExt;

use super::GpuError;

/// Runs `f` inside validation and out-of-memory error scopes, so a device error caused by
/// what `f` records becomes a [`GpuError::Device`] instead of reaching the device's
/// uncaptured-error handler (wgpu's default one panics).
pub(crate) fn scoped<T>(
    device: &wgpu::Device,
    during: &'static str,
    f: impl FnOnce() -> Result<T, GpuError>,
) -> Result<T, GpuError> {
    let memory = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
    let validation = device.push_error_scope(wgpu::ErrorFilter::Validation);
    let result = f();
    let validation = pollster::block_on(validation.pop());
    let memory = pollster::block_on(memory.pop());
    match validation.or(memory) {
        Some(error) => Err(GpuError::Device {
            during,
            message: error.to_string(),
        }),
        None => result,
    }
}

/// The smallest buffer the renderer creates: bindings of size 0 are invalid, and a runtime
/// array binding needs room for one element (48 bytes is the largest element).
const MIN_BUFFER: usize = 64;

/// A buffer holding `contents` (zero-padded to [`MIN_BUFFER`]), refused with
/// [`GpuError::TooLarge`] when it exceeds the device's buffer or storage binding limits.
pub(crate) fn buffer_with(
    device: &wgpu::Device,
    label: &'static str,
    contents: &[u8],
    usage: wgpu::BufferUsages,
) -> Result<wgpu::Buffer, GpuError> {
    check_size(device, label, contents.len() as u64, usage)?;
    let padded;
    let contents = if contents.len() < MIN_BUFFER {
        padded = {
            let mut bytes = contents.to_vec();
            bytes.resize(MIN_BUFFER, 0);
            bytes
        };
        &padded[..]
    } else {
        contents
    };
    Ok(
        device.create_buffer_init(&wgpu::util::BufferInitDescriptor {
            label: Some(label),
            contents,
            usage,
        }),
    )
}

/// A zeroed buffer of `size` bytes (at least [`MIN_BUFFER`]), limit-checked like
/// [`buffer_with`].
pub(crate) fn zeroed_buffer(
    device: &wgpu::Device,
    label: &'static str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> Result<wgpu::Buffer, GpuError> {
    check_size(device, label, size, usage)?;
    Ok(device.create_buffer(&wgpu::BufferDescriptor {
        label: Some(label),
        size: size
            .max(MIN_BUFFER as u64)
            .next_multiple_of(wgpu::COPY_BUFFER_ALIGNMENT),
        usage,
        mapped_at_creation: false,
    }))
}

fn check_size(
    device: &wgpu::Device,
    what: &'static str,
    size: u64,
    usage: wgpu::BufferUsages,
) -> Result<(), GpuError> {
    let limits = device.limits();
    let mut limit = limits.max_buffer_size;
    if usage.contains(wgpu::BufferUsages::STORAGE) {
        limit = limit.min(limits.max_storage_buffer_binding_size);
    }
    if size > limit {
        return Err(GpuError::TooLarge {
            what,
            needed: size,
            limit,
        });
    }
    Ok(())
}

/// Workgroups for `items` invocations of a 64-wide kernel, in two dimensions when one
/// would exceed `max_per_dimension` (the shaders flatten `(x, y)` back).
pub(crate) fn workgroups(items: u32, max_per_dimension: u32) -> (u32, u32) {
    let groups = items.div_ceil(64).max(1);
    let max = max_per_dimension.max(1);
    if groups <= max {
        (groups, 1)
    } else {
        (max, groups.div_ceil(max))
    }
}

/// Copies `size` bytes of `source` (which needs `COPY_SRC`) into a staging buffer and
/// reads them back, waiting for the device.
pub(crate) fn read_buffer(
    device: &wgpu::Device,
    queue: &wgpu::Queue,
    source: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    if size == 0 {
        return Ok(Vec::new());
    }
    let staging = scoped(device, "read-back", || {
        let staging = zeroed_buffer(
            device,
            "read-back staging",
            size,
            wgpu::BufferUsages::MAP_READ | wgpu::BufferUsages::COPY_DST,
        )?;
        let mut encoder = device.create_command_encoder(&wgpu::CommandEncoderDescriptor {
            label: Some("read-back"),
        });
        encoder.copy_buffer_to_buffer(source, 0, &staging, 0, size);
        queue.submit([encoder.finish()]);
        Ok(staging)
    })?;
    map_and_read(device, &staging, size)
}

/// Maps the first `size` bytes of a `MAP_READ` buffer (after the work writing it was
/// submitted), copies them out and unmaps.
pub(crate) fn map_and_read(
    device: &wgpu::Device,
    staging: &wgpu::Buffer,
    size: u64,
) -> Result<Vec<u8>, GpuError> {
    let (sender, receiver) = mpsc::channel();
    staging.map_async(wgpu::MapMode::Read, ..size, move |result| {
        // The receiver outlives the poll below; a failed send only means nobody listens.
        let _ = sender.send(result);
    });
    device
        .poll(wgpu::PollType::wait_indefinitely())
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    receiver
        .recv()
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .map_err(|e| GpuError::Readback(e.to_string()))?;
    let bytes = staging
        .get_mapped_range(..size)
        .map_err(|e| GpuError::Readback(e.to_string()))?
        .to_vec();
    staging.unmap();
    Ok(bytes)
}

#[cfg(test)]
mod tests {
    use super::*;

    #[test]
    fn workgroups_fold_into_two_dimensions() {
        assert_eq!(workgroups(0, 65_535), (1, 1));
        assert_eq!(workgroups(64 * 10, 65_535), (10, 1));
        assert_eq!(workgroups(64 * 70_000, 65_535), (65_535, 2));
        assert_eq!(workgroups(u32::MAX, 65_535), (65_535, 1025));
    }
}
