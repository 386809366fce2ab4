//! The compute pipelines of the three stages (`shaders/forces.wgsl`, `shaders/relax.wgsl`,
//! `shaders/reduce.wgsl`), each compiled with the shared records and the generated constants first.

use super::records::{Params, SHADERS, stage_source};

/// The compiled pipelines of the three stages and their layouts, for one device.
#[derive(Debug)]
pub(super) struct Pipelines {
    pub(super) forces: wgpu::ComputePipeline,
    pub(super) relax: wgpu::ComputePipeline,
    pub(super) reduce: wgpu::ComputePipeline,
    pub(super) forces_layout: wgpu::BindGroupLayout,
    pub(super) relax_layout: wgpu::BindGroupLayout,
    pub(super) reduce_layout: wgpu::BindGroupLayout,
}

#[derive(Debug)]
pub(super) struct Shared {
    pub(super) device: wgpu::Device,
    pub(super) queue: wgpu::Queue,
    pub(super) adapter: String,
    pub(super) info: wgpu::AdapterInfo,
    pub(super) pipelines: Pipelines,
}

fn storage_entry(binding: u32, read_only: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Storage { read_only },
            has_dynamic_offset: false,
            min_binding_size: None,
        },
        count: None,
    }
}

fn uniform_entry(binding: u32, dynamic: bool) -> wgpu::BindGroupLayoutEntry {
    wgpu::BindGroupLayoutEntry {
        binding,
        visibility: wgpu::ShaderStages::COMPUTE,
        ty: wgpu::BindingType::Buffer {
            ty: wgpu::BufferBindingType::Uniform,
            has_dynamic_offset: dynamic,
            min_binding_size: wgpu::BufferSize::new(std::mem::size_of::<Params>() as u64).filter(|_| dynamic),
        },
        count: None,
    }
}

impl Pipelines {
    pub(super) fn new(device: &wgpu::Device) -> Self {
        let layout = |label, entries: &[wgpu::BindGroupLayoutEntry]| {
            device.create_bind_group_layout(&wgpu::BindGroupLayoutDescriptor {
                label: Some(label),
                entries,
            })
        };
        let forces_layout = layout(
            "forces",
            &[
                uniform_entry(0, true),
                storage_entry(1, true),
                storage_entry(2, false),
                storage_entry(3, true),
                storage_entry(4, true),
                storage_entry(5, false),
            ],
        );
        let relax_layout = layout(
            "relax",
            &[
                uniform_entry(0, true),
                storage_entry(1, true),
                storage_entry(2, true),
                storage_entry(3, false),
                storage_entry(4, true),
                storage_entry(5, true),
                storage_entry(6, true),
                storage_entry(7, true),
                uniform_entry(8, false),
                storage_entry(9, false),
            ],
        );
        let reduce_layout = layout("reduce", &[uniform_entry(0, true), storage_entry(1, false)]);
        let pipeline = |name: &str, src: &str, bgl: &wgpu::BindGroupLayout| {
            let module = device.create_shader_module(wgpu::ShaderModuleDescriptor {
                label: Some(name),
                source: wgpu::ShaderSource::Wgsl(stage_source(src).into()),
            });
            let pl = device.create_pipeline_layout(&wgpu::PipelineLayoutDescriptor {
                label: Some(name),
                bind_group_layouts: &[Some(bgl)],
                immediate_size: 0,
            });
            device.create_compute_pipeline(&wgpu::ComputePipelineDescriptor {
                label: Some(name),
                layout: Some(&pl),
                module: &module,
                entry_point: Some("main"),
                compilation_options: Default::default(),
                cache: None,
            })
        };
        Self {
            forces: pipeline("forces.wgsl", SHADERS[0].1, &forces_layout),
            relax: pipeline("relax.wgsl", SHADERS[1].1, &relax_layout),
            reduce: pipeline("reduce.wgsl", SHADERS[2].1, &reduce_layout),
            forces_layout,
            relax_layout,
            reduce_layout,
        }
    }
}
