// Benchmarks, the stability part: the hard inputs every method is run on.
//
// Each case is a small G-buffer (usually one row of points, each a variation of the case)
// with its shading inputs, or a scene that goes through the whole pipeline (geometry,
// rasterization, Gouraud's and flat's points) when what is hard lies there: back faces,
// a highlight inside one large triangle, a scene far from the world's origin or a tiny one.
// bench/stability.h runs every method on them against the double reference; the tests
// (tests/test_stability.cpp) run the same cases, so the table, the chart and the tests
// can never describe different inputs.
#pragma once

#include "gbuffer/gbuffer.h"
#include "geometry/material_table.h"
#include "geometry/view_geometry.h"
#include "scene/mesh.h"
#include "scene/scene.h"
#include "shading/shading_inputs.h"

#include <cmath>
#include <memory>
#include <string>
#include <vector>

namespace phongcl::bench {

// A scene ready for the pipeline: its meshes, material table and eye-space geometry (which
// points into the meshes, so the three live together and never move).
struct StabilityScene {
    Scene scene;
    std::vector<Mesh> meshes;
    MaterialTable table;
    ViewGeometry view;
    ShadingInputs inputs;
    GBuffer gbuffer;  // rasterized from `view`
};

struct StabilityCase {
    std::string group;        // normals, lights, powers, depth cue, scale, interpolation, denormals, culling
    std::string family;       // cases that vary one parameter share a family (and a chart)
    std::string name;         // unique: the family and its parameter's value
    std::string parameter;    // what the family varies ("" when it varies nothing)
    double value = NAN;       // the parameter's value in this case
    std::string description;  // what the pixels hold, one line

    // What per-pixel methods shade.
    GBuffer gbuffer;
    ShadingInputs inputs;

    // Pipeline cases: the scene the methods render (Gouraud and flat only run here), and the
    // reference's own G-buffer and inputs: the same surfaces without what the case makes hard
    // (the scene moved back to the origin, scaled up to unit size), or, when nothing is
    // moved, the G-buffer above. Null for G-buffer cases.
    std::shared_ptr<const StabilityScene> scene;
    std::shared_ptr<const StabilityScene> reference_scene;

    bool renders_scene() const { return scene != nullptr; }
};

// Every case, in table order. Deterministic: a fixed seed, so every run shades the same pixels.
std::vector<StabilityCase> stability_cases();

// The same list without the cases of 4,096 lights and more (the 65,536-light one takes seconds
// for the double reference), for a quick run.
std::vector<StabilityCase> quick_stability_cases();

// The groups in table order.
const std::vector<std::string>& stability_groups();

}  // namespace phongcl::bench
