// Embind: the built-in demo corpus (synthetic emotional walking), made in the worker.
// Options are a plain object {seed, actors, takes, fps}; missing fields take the defaults
// (2007, 13, 3, 60). Everything returned is a plain JS value.
#include "convert.hpp"
#include "demo_corpus.hpp"

namespace anechoic::bindings {
namespace {

DemoCorpusOptions optionsFromJs(const val& options) {
    DemoCorpusOptions o;
    if (options.isUndefined() || options.isNull()) return o;
    auto number = [&](const char* key, double fallback) {
        const val v = options[key];
        return v.isUndefined() ? fallback : v.as<double>();
    };
    const double seed = number("seed", static_cast<double>(o.seed));
    if (!(seed >= 0 && seed <= 9007199254740991.0 && seed == static_cast<double>(static_cast<std::uint64_t>(seed))))
        throw std::invalid_argument("demo corpus: seed must be a whole number from 0 to 2^53 - 1");
    o.seed = static_cast<std::uint64_t>(seed);
    auto integer = [&](const char* key, int fallback) {
        const double v = number(key, fallback);
        if (!(v >= -1e9 && v <= 1e9) || v != static_cast<double>(static_cast<int>(v)))
            throw std::invalid_argument(std::string("demo corpus: ") + key + " must be a whole number");
        return static_cast<int>(v);
    };
    o.actors = integer("actors", o.actors);
    o.takes = integer("takes", o.takes);
    o.fps = integer("fps", o.fps);
    validateDemoOptions(o);
    return o;
}

val fileToJs(const DemoFile& file) {
    val out = val::object();
    out.set("name", file.name);
    out.set("text", file.text);
    return out;
}

// [{name, actor, style, take}] in corpus order; cheap, no motion is generated.
val layout(const val& options) {
    return guarded([&] {
        val out = val::array();
        for (const DemoTrialId& id : demoCorpusLayout(optionsFromJs(options))) {
            val trial = val::object();
            trial.set("name", demoFileName(id));
            trial.set("actor", id.actor);
            trial.set("style", std::string(emotionName(id.style)));
            trial.set("take", id.take);
            out.call<void>("push", trial);
        }
        return out;
    });
}

// {name, text} of the index-th file of the layout.
val file(const val& options, int index) {
    return guarded([&] {
        const DemoCorpusOptions o = optionsFromJs(options);
        const std::vector<DemoTrialId> trials = demoCorpusLayout(o);
        if (index < 0 || index >= static_cast<int>(trials.size()))
            throw std::out_of_range("demo file " + std::to_string(index) + " is outside 0.." +
                                    std::to_string(trials.size() - 1));
        return fileToJs(generateDemoFile(o, trials[static_cast<std::size_t>(index)]));
    });
}

// The index-th walk as a Motion handle, without BVH text (the caller deletes it): the fast
// path when the app only needs the motions. Equals readBvh(generateDemoFile(...).text) up
// to the 6 digits of the text.
Motion motion(const val& options, int index) {
    return guarded([&] {
        const DemoCorpusOptions o = optionsFromJs(options);
        const std::vector<DemoTrialId> trials = demoCorpusLayout(o);
        if (index < 0 || index >= static_cast<int>(trials.size()))
            throw std::out_of_range("demo file " + std::to_string(index) + " is outside 0.." +
                                    std::to_string(trials.size() - 1));
        return generateDemoWalk(o, trials[static_cast<std::size_t>(index)]).motion;
    });
}

// [{name, text}] of every file.
val corpus(const val& options) {
    return guarded([&] {
        const DemoCorpusOptions o = optionsFromJs(options);
        val out = val::array();
        for (const DemoTrialId& id : demoCorpusLayout(o)) out.call<void>("push", fileToJs(generateDemoFile(o, id)));
        return out;
    });
}

}  // namespace

EMSCRIPTEN_BINDINGS(demo) {
    emscripten::function("demoCorpusLayout", &layout);
    emscripten::function("generateDemoFile", &file);
    emscripten::function("generateDemoCorpus", &corpus);
    emscripten::function("generateDemoMotion", &motion);
}

}  // namespace anechoic::bindings
