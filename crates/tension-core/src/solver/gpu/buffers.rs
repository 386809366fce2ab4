//! The buffers of one net on one device, what the CPU last knew to be in them, and the uploads
//! that keep them in step with the solver (only what changed is written again).

use super::GpuSolver;
use super::device::block_on;
use super::records::*;
use crate::error::GpuError;
use crate::net::{FloorRecord, SLICE, TensionNet};
use crate::solver::Solver;
use crate::solver::forces;
use crate::spring::SpringLaw;

/// The buffers of one net on one device, and what the CPU last knew to be in them.
#[derive(Debug)]
pub(super) struct NetBuffers {
    pub(super) gpu: GpuSolver,
    pub(super) n: usize,
    pub(super) slice_count: u32,
    pub(super) partial_count: u32,
    pub(super) positions: [wgpu::Buffer; 3],
    /// Which of `positions` hold x, prev and out now.
    pub(super) roles: [usize; 3],
    pub(super) ext: wgpu::Buffer,
    /// The net's shape preload, the value of `ext` at points no fiber pulls (None: zero).
    pub(super) preload: Option<wgpu::Buffer>,
    // Held so the bind groups that name them stay valid.
    pub(super) _rows: wgpu::Buffer,
    pub(super) _slots: wgpu::Buffer,
    pub(super) floors: wgpu::Buffer,
    pub(super) laws: wgpu::Buffer,
    pub(super) reduce: wgpu::Buffer,
    pub(super) params: wgpu::Buffer,
    pub(super) forced: wgpu::Buffer,
    pub(super) fibers: wgpu::Buffer,
    pub(super) header_readback: wgpu::Buffer,
    pub(super) positions_readback: wgpu::Buffer,
    /// Relax bind groups by (x, prev) roles (out is the third).
    pub(super) relax_groups: Vec<wgpu::BindGroup>,
    /// Forces bind groups by x role.
    pub(super) forces_groups: Vec<wgpu::BindGroup>,
    pub(super) reduce_group: wgpu::BindGroup,
    /// What the GPU's x and prev buffers hold, and the floors it has.
    pub(super) mirror_x: Vec<[f32; 4]>,
    pub(super) mirror_prev: Vec<[f32; 4]>,
    pub(super) mirror_floors: Vec<FloorRecord>,
    /// The spring laws last uploaded (those that follow an activation change with it).
    pub(super) mirror_laws: Vec<SpringLaw>,
    /// The forced points and fibers uploaded, and how many.
    pub(super) uploaded_forces: (Vec<ForcedRecord>, Vec<FiberRecord>),
    pub(super) forced_count: u32,
}

/// A solver's GPU state: the device it uses and, once a solve ran, its net's buffers. A clone keeps
/// the device and uploads the net again on its next solve (two solvers never share state buffers).
#[derive(Debug, Default)]
pub(crate) struct GpuSlot {
    pub(super) gpu: Option<GpuSolver>,
    pub(super) buffers: Option<Box<NetBuffers>>,
}

impl Clone for GpuSlot {
    fn clone(&self) -> Self {
        Self {
            gpu: self.gpu.clone(),
            buffers: None,
        }
    }
}

pub(super) const POS_BYTES: u64 = 16;

fn perm_index(x: usize, prev: usize) -> usize {
    x * 3 + prev
}

impl NetBuffers {
    pub(super) fn new(gpu: &GpuSolver, net: &TensionNet) -> Result<Self, GpuError> {
        let device = &gpu.shared.device;
        if net.laws.len() > MAX_LAWS {
            return Err(GpuError::TooManyLaws {
                laws: net.laws.len(),
                max: MAX_LAWS,
            });
        }
        let n = net.point_count();
        let slice_count = n.div_ceil(SLICE) as u32;
        let partial_count = (n as u32).div_ceil(RELAX_WG).max(1);
        let slots: Vec<SlotRecord> = (0..net.neighbours.len())
            .map(|s| SlotRecord {
                neighbour: net.neighbours[s],
                law: net.law[s],
                rest_len: net.rest_len[s],
            })
            .collect();
        let limits = device.limits();
        let slot_bytes = (slots.len() * std::mem::size_of::<SlotRecord>()) as u64;
        let pos_bytes = (n as u64 * POS_BYTES).max(POS_BYTES);
        for (what, bytes) in [("arc slots", slot_bytes), ("positions", pos_bytes)] {
            let limit = limits.max_storage_buffer_binding_size.min(limits.max_buffer_size);
            if bytes > limit {
                return Err(GpuError::BufferTooLarge { what, bytes, limit });
            }
        }
        let mut rows: Vec<u32> = net.slice_base.clone();
        rows.extend(
            net.degree
                .iter()
                .zip(&net.kinds)
                .map(|(&d, k)| if k.is_free() { d } else { d | FIXED_BIT }),
        );
        let mut laws = vec![SpringLaw::new(0.0, 2.0, 1.0); MAX_LAWS];
        laws[..net.laws.len()].copy_from_slice(&net.laws);

        let scope = device.push_error_scope(wgpu::ErrorFilter::Validation);
        let oom = device.push_error_scope(wgpu::ErrorFilter::OutOfMemory);
        use wgpu::BufferUsages as U;
        let init = |label: &str, bytes: &[u8], usage: U| {
            let size = (bytes.len() as u64).max(16).next_multiple_of(4);
            let b = device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size,
                usage: usage | U::COPY_DST,
                mapped_at_creation: false,
            });
            if !bytes.is_empty() {
                gpu.shared.queue.write_buffer(&b, 0, bytes);
            }
            b
        };
        let empty = |label: &str, size: u64, usage: U| {
            device.create_buffer(&wgpu::BufferDescriptor {
                label: Some(label),
                size: size.max(16),
                usage,
                mapped_at_creation: false,
            })
        };
        let pos_usage = U::STORAGE | U::COPY_DST | U::COPY_SRC;
        let positions = [
            empty("x", pos_bytes, pos_usage),
            empty("prev", pos_bytes, pos_usage),
            empty("out", pos_bytes, pos_usage),
        ];
        // Every point's external force starts at the net's shape preload (zero without one).
        let ext = if net.preload.is_empty() {
            empty("ext", pos_bytes, U::STORAGE | U::COPY_DST)
        } else {
            init("ext", bytemuck::cast_slice(&net.preload), U::STORAGE)
        };
        let preload =
            (!net.preload.is_empty()).then(|| init("preload", bytemuck::cast_slice(&net.preload), U::COPY_SRC));
        let rows = init("rows", bytemuck::cast_slice(&rows), U::STORAGE);
        let slots = init("slots", bytemuck::cast_slice(&slots), U::STORAGE);
        let floors = init("floors", bytemuck::cast_slice(&net.floors), U::STORAGE);
        let laws = init("laws", bytemuck::cast_slice(&laws), U::UNIFORM | U::COPY_DST);
        let header = std::mem::size_of::<ReduceHeader>() as u64;
        let reduce = empty(
            "reduce",
            header + partial_count as u64 * std::mem::size_of::<SweepRecord>() as u64,
            U::STORAGE | U::COPY_DST | U::COPY_SRC,
        );
        let params = empty("params", PARAMS_STRIDE * MAX_BATCH as u64, U::UNIFORM | U::COPY_DST);
        let forced = empty("forced", 32, U::STORAGE | U::COPY_DST);
        let fibers = empty("fibers", 32, U::STORAGE | U::COPY_DST);
        let header_readback = empty("reduce readback", header, U::MAP_READ | U::COPY_DST);
        let positions_readback = empty("positions readback", 2 * pos_bytes, U::MAP_READ | U::COPY_DST);
        let p = &gpu.shared.pipelines;
        let params_binding = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &params,
            offset: 0,
            size: wgpu::BufferSize::new(std::mem::size_of::<Params>() as u64),
        });
        let mut relax_groups = Vec::with_capacity(9);
        for xr in 0..3 {
            for pr in 0..3 {
                // Only permutations are used; the diagonal is never bound (x and prev differ).
                let outr = if xr == pr { (xr + 1) % 3 } else { 3 - xr - pr };
                let pr = if xr == pr { (xr + 2) % 3 } else { pr };
                let buffers = [
                    &positions[xr],
                    &positions[pr],
                    &positions[outr],
                    &ext,
                    &rows,
                    &slots,
                    &floors,
                    &laws,
                    &reduce,
                ];
                let mut entries = vec![wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params_binding.clone(),
                }];
                entries.extend(buffers.iter().enumerate().map(|(k, b)| wgpu::BindGroupEntry {
                    binding: k as u32 + 1,
                    resource: b.as_entire_binding(),
                }));
                relax_groups.push(device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("relax"),
                    layout: &p.relax_layout,
                    entries: &entries,
                }));
            }
        }
        let reduce_group = device.create_bind_group(&wgpu::BindGroupDescriptor {
            label: Some("reduce"),
            layout: &p.reduce_layout,
            entries: &[
                wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params_binding.clone(),
                },
                wgpu::BindGroupEntry {
                    binding: 1,
                    resource: reduce.as_entire_binding(),
                },
            ],
        });
        let mut me = Self {
            gpu: gpu.clone(),
            n,
            slice_count,
            partial_count,
            positions,
            roles: [0, 1, 2],
            ext,
            preload,
            _rows: rows,
            _slots: slots,
            floors,
            laws,
            reduce,
            params,
            forced,
            fibers,
            header_readback,
            positions_readback,
            relax_groups,
            forces_groups: Vec::new(),
            reduce_group,
            // NaN bits never equal a real position, so the first sync uploads everything.
            mirror_x: vec![[f32::NAN; 4]; n],
            mirror_prev: vec![[f32::NAN; 4]; n],
            mirror_floors: net.floors.clone(),
            mirror_laws: net.laws.clone(),
            uploaded_forces: (Vec::new(), Vec::new()),
            forced_count: 0,
        };
        me.rebuild_forces_groups();
        if let Some(e) = block_on(oom.pop()) {
            drop(block_on(scope.pop()));
            return Err(GpuError::Device { reason: e.to_string() });
        }
        if let Some(e) = block_on(scope.pop()) {
            return Err(GpuError::Device { reason: e.to_string() });
        }
        Ok(me)
    }

    pub(super) fn rebuild_forces_groups(&mut self) {
        let device = &self.gpu.shared.device;
        let params_binding = wgpu::BindingResource::Buffer(wgpu::BufferBinding {
            buffer: &self.params,
            offset: 0,
            size: wgpu::BufferSize::new(std::mem::size_of::<Params>() as u64),
        });
        self.forces_groups = (0..3)
            .map(|xr| {
                let buffers = [&self.positions[xr], &self.ext, &self.forced, &self.fibers, &self.reduce];
                let mut entries = vec![wgpu::BindGroupEntry {
                    binding: 0,
                    resource: params_binding.clone(),
                }];
                entries.extend(buffers.iter().enumerate().map(|(k, b)| wgpu::BindGroupEntry {
                    binding: k as u32 + 1,
                    resource: b.as_entire_binding(),
                }));
                device.create_bind_group(&wgpu::BindGroupDescriptor {
                    label: Some("forces"),
                    layout: &self.gpu.shared.pipelines.forces_layout,
                    entries: &entries,
                })
            })
            .collect();
    }

    pub(super) fn queue(&self) -> &wgpu::Queue {
        &self.gpu.shared.queue
    }

    /// Uploads the records of `now` that differ from `mirror` (in runs), then remembers them.
    pub(super) fn upload_changes<T: bytemuck::Pod + PartialEq>(
        queue: &wgpu::Queue,
        buf: &wgpu::Buffer,
        now: &[T],
        mirror: &mut [T],
    ) {
        let size = std::mem::size_of::<T>();
        let same = |a: &T, b: &T| bytemuck::bytes_of(a) == bytemuck::bytes_of(b);
        let mut i = 0;
        while i < now.len() {
            if same(&now[i], &mirror[i]) {
                i += 1;
                continue;
            }
            // A run of changes, bridging gaps of up to 64 unchanged records.
            let start = i;
            let mut end = i + 1;
            let mut gap = 0;
            let mut j = end;
            while j < now.len() && gap <= 64 {
                if same(&now[j], &mirror[j]) {
                    gap += 1;
                } else {
                    gap = 0;
                    end = j + 1;
                }
                j += 1;
            }
            queue.write_buffer(buf, (start * size) as u64, bytemuck::cast_slice(&now[start..end]));
            mirror[start..end].copy_from_slice(&now[start..end]);
            i = end;
        }
    }

    /// Brings the GPU's x (and prev, unless it is to be a copy of x), floors and forces up to the solver's.
    pub(super) fn sync(&mut self, solver: &Solver, with_prev: bool, encoder: &mut wgpu::CommandEncoder) {
        let queue = self.gpu.shared.queue.clone();
        let [xr, pr, _] = self.roles;
        Self::upload_changes(&queue, &self.positions[xr], &solver.x, &mut self.mirror_x);
        if with_prev {
            Self::upload_changes(&queue, &self.positions[pr], &solver.prev, &mut self.mirror_prev);
        } else {
            encoder.copy_buffer_to_buffer(
                &self.positions[xr],
                0,
                &self.positions[pr],
                0,
                self.n as u64 * POS_BYTES,
            );
            self.mirror_prev.copy_from_slice(&self.mirror_x);
        }
        Self::upload_changes(&queue, &self.floors, &solver.floors, &mut self.mirror_floors);
        Self::upload_changes(&queue, &self.laws, &solver.net.laws, &mut self.mirror_laws);
        let forces = forces::forced_records(&solver.net, &solver.activations, &solver.applied);
        if forces != self.uploaded_forces {
            let device = &self.gpu.shared.device;
            let (forced, fibers) = &forces;
            let mut regroup = false;
            for (buf, bytes, label) in [
                (&mut self.forced, bytemuck::cast_slice::<_, u8>(forced), "forced"),
                (&mut self.fibers, bytemuck::cast_slice::<_, u8>(fibers), "fibers"),
            ] {
                if bytes.len() as u64 > buf.size() {
                    *buf = device.create_buffer(&wgpu::BufferDescriptor {
                        label: Some(label),
                        size: (bytes.len() as u64).next_power_of_two(),
                        usage: wgpu::BufferUsages::STORAGE | wgpu::BufferUsages::COPY_DST,
                        mapped_at_creation: false,
                    });
                    regroup = true;
                }
                if !bytes.is_empty() {
                    queue.write_buffer(buf, 0, bytes);
                }
            }
            if regroup {
                self.rebuild_forces_groups();
            }
            // Points no longer forced must read their preload (zero without one).
            match &self.preload {
                Some(preload) => encoder.copy_buffer_to_buffer(preload, 0, &self.ext, 0, preload.size()),
                None => encoder.clear_buffer(&self.ext, 0, None),
            }
            self.forced_count = forced.len() as u32;
            self.uploaded_forces = forces;
        }
    }

    /// Runs up to `params.len()` sweeps from the controller state `control`, then reads the
    /// controller and the sweeps' records back.
    pub(super) fn run_batch(
        &mut self,
        mut encoder: wgpu::CommandEncoder,
        params: &[Params],
        control: Control,
    ) -> Result<ReduceHeader, GpuError> {
        let queue = self.queue().clone();
        let mut bytes = vec![0u8; PARAMS_STRIDE as usize * params.len()];
        for (k, p) in params.iter().enumerate() {
            let at = k * PARAMS_STRIDE as usize;
            bytes[at..at + std::mem::size_of::<Params>()].copy_from_slice(bytemuck::bytes_of(p));
        }
        queue.write_buffer(&self.params, 0, &bytes);
        queue.write_buffer(&self.reduce, 0, bytemuck::bytes_of(&control));
        let p = &self.gpu.shared.pipelines;
        {
            let mut pass = encoder.begin_compute_pass(&wgpu::ComputePassDescriptor {
                label: Some("sweeps"),
                timestamp_writes: None,
            });
            let mut roles = self.roles;
            for k in 0..params.len() {
                let offset = [(k as u64 * PARAMS_STRIDE) as u32];
                let [xr, pr, _] = roles;
                if self.forced_count > 0 {
                    pass.set_pipeline(&p.forces);
                    pass.set_bind_group(0, &self.forces_groups[xr], &offset);
                    pass.dispatch_workgroups(self.forced_count.div_ceil(FORCES_WG), 1, 1);
                }
                pass.set_pipeline(&p.relax);
                pass.set_bind_group(0, &self.relax_groups[perm_index(xr, pr)], &offset);
                pass.dispatch_workgroups(self.partial_count, 1, 1);
                pass.set_pipeline(&p.reduce);
                pass.set_bind_group(0, &self.reduce_group, &offset);
                pass.dispatch_workgroups(1, 1, 1);
                roles = rotate(roles);
            }
        }
        let header = std::mem::size_of::<ReduceHeader>() as u64;
        encoder.copy_buffer_to_buffer(&self.reduce, 0, &self.header_readback, 0, header);
        queue.submit([encoder.finish()]);
        let data = self.read(&self.header_readback, header)?;
        Ok(*bytemuck::from_bytes::<ReduceHeader>(&data))
    }

    pub(super) fn read(&self, buf: &wgpu::Buffer, bytes: u64) -> Result<Vec<u8>, GpuError> {
        let slice = buf.slice(..bytes);
        let (tx, rx) = std::sync::mpsc::channel();
        slice.map_async(wgpu::MapMode::Read, move |r| drop(tx.send(r)));
        self.gpu
            .shared
            .device
            .poll(wgpu::PollType::wait_indefinitely())
            .map_err(|e| GpuError::Device { reason: e.to_string() })?;
        rx.recv()
            .map_err(|e| GpuError::Device { reason: e.to_string() })?
            .map_err(|e| GpuError::Device { reason: e.to_string() })?;
        let out = slice
            .get_mapped_range()
            .map_err(|e| GpuError::Device { reason: e.to_string() })?
            .to_vec();
        buf.unmap();
        Ok(out)
    }

    /// Reads x (and prev) back into the solver and the mirrors.
    pub(super) fn download(&mut self, solver: &mut Solver, with_prev: bool) -> Result<(), GpuError> {
        let bytes = self.n as u64 * POS_BYTES;
        if bytes == 0 {
            return Ok(());
        }
        let mut encoder = self.gpu.shared.device.create_command_encoder(&Default::default());
        let [xr, pr, _] = self.roles;
        encoder.copy_buffer_to_buffer(&self.positions[xr], 0, &self.positions_readback, 0, bytes);
        if with_prev {
            encoder.copy_buffer_to_buffer(&self.positions[pr], 0, &self.positions_readback, bytes, bytes);
        }
        self.queue().submit([encoder.finish()]);
        let data = self.read(&self.positions_readback, if with_prev { 2 * bytes } else { bytes })?;
        let recs: &[[f32; 4]] = bytemuck::cast_slice(&data);
        solver.x.copy_from_slice(&recs[..self.n]);
        self.mirror_x.copy_from_slice(&recs[..self.n]);
        if with_prev {
            solver.prev.copy_from_slice(&recs[self.n..]);
            self.mirror_prev.copy_from_slice(&recs[self.n..]);
        }
        Ok(())
    }
}

/// prev <- x <- out, as `Solver::sweep_with` rotates its buffers.
pub(super) fn rotate([x, prev, out]: [usize; 3]) -> [usize; 3] {
    [out, x, prev]
}
