// Embind: BVH parsing and the Motion handle.
//
// Ownership: parseBvh() and readBvh() return a new Motion handle that the caller owns
// and must release with motion.delete(). Every other function returns plain JS values
// (copies), which need no deletion.
#include "bvh.hpp"
#include "convert.hpp"

namespace anechoic::bindings {
namespace {

val jointNames(const Motion& m) {
    val out = val::array();
    for (const Joint& j : m.joints) out.call<void>("push", j.name);
    return out;
}
val jointParents(const Motion& m) {
    std::vector<int> parents;
    for (const Joint& j : m.joints) parents.push_back(j.parent);
    return copyToTypedArray(parents);
}
val jointOffsets(const Motion& m) {
    std::vector<double> offsets;
    for (const Joint& j : m.joints) offsets.insert(offsets.end(), {j.offset.x(), j.offset.y(), j.offset.z()});
    return copyToTypedArray(offsets);
}
val endSiteParents(const Motion& m) {
    std::vector<int> parents;
    for (const EndSite& site : m.endSites) parents.push_back(site.parent);
    return copyToTypedArray(parents);
}
val jointAndEndSitePositions(const Motion& m) {
    return guarded([&] { return copyToTypedArray(allJointAndEndSitePositions(m)); });
}
val channelValues(const Motion& m) { return copyToTypedArray(m.frames); }
val jointPositions(const Motion& m) {
    return guarded([&] { return copyToTypedArray(allJointPositions(m)); });
}
val framePositions(const Motion& m, int frame) {
    return guarded([&] {
        const Pose pose = forwardKinematics(m, frame);
        std::vector<double> out;
        for (const Eigen::Vector3d& p : pose.positions) out.insert(out.end(), {p.x(), p.y(), p.z()});
        return copyToTypedArray(out);
    });
}
std::string toBvh(const Motion& m, int precision) {
    return guarded([&] { return writeBvh(m, precision); });
}

val parseResultToJs(BvhParseResult result) {
    val out = val::object();
    val diagnostics = val::array();
    for (const Diagnostic& d : result.diagnostics) diagnostics.call<void>("push", diagnosticToJs(d));
    out.set("diagnostics", diagnostics);
    out.set("motion", result.motion ? val(std::move(*result.motion)) : val::null());
    return out;
}

// {motion: Motion | null, diagnostics: [...]}: never throws for bad input.
val parse(const std::string& text, const std::string& fileName) {
    return guarded([&] { return parseResultToJs(parseBvh(text, fileName)); });
}
// Same, for the file's bytes (a Uint8Array, e.g. new Uint8Array(await file.arrayBuffer())):
// one copy into wasm memory instead of Embind's per-character string conversion, which
// costs more than parsing.
val parseBytes(const val& bytes, const std::string& fileName) {
    return guarded([&] {
        std::string text(bytes["length"].as<std::size_t>(), '\0');
        val(emscripten::typed_memory_view(text.size(), reinterpret_cast<unsigned char*>(text.data())))
            .call<void>("set", bytes);
        return parseResultToJs(parseBvh(text, fileName));
    });
}
// Throws a JS Error ("file:line:column: error: ...") for the first error.
Motion read(const std::string& text, const std::string& fileName) {
    return guarded([&] { return readBvh(text, fileName); });
}

}  // namespace

EMSCRIPTEN_BINDINGS(motion) {
    using namespace emscripten;
    class_<Motion>("Motion")
        .property("frameCount", &Motion::frameCount)
        .property("frameTime", &Motion::frameTime)
        .property("channelCount", &Motion::channelCount)
        .function("jointCount", optional_override([](const Motion& m) { return static_cast<int>(m.joints.size()); }))
        .function("jointNames", &jointNames)
        .function("jointParents", &jointParents)
        .function("jointOffsets", &jointOffsets)
        .function("channelValues", &channelValues)
        .function("jointPositions", &jointPositions)
        .function("endSiteParents", &endSiteParents)
        .function("jointAndEndSitePositions", &jointAndEndSitePositions)
        .function("framePositions", &framePositions)
        .function("toBvh", &toBvh);
    function("parseBvh", &parse);
    function("parseBvhBytes", &parseBytes);
    function("readBvh", &read);
}

}  // namespace anechoic::bindings
