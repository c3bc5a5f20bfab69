// Validation the paper could not do (issue 17, item 5), on new actors:
//  (a) leave-one-actor-out held-out VAF per n for the anechoic model, PCA and FastICA
//      (separation/group_validation.hpp): sources learned without actor k, only actor k's
//      weights (and delays) fitted;
//  (b) the model order chosen by evidence: the smallest n whose anechoic held-out VAF is within
//      0.5 percentage points of the best;
//  (c) how distinguishable the styles are: every sample of actor k classified from its held-out
//      anechoic weights (the fold's sources, at `classifySources`) by the nearest style mean of the
//      other actors' weights, each weight scaled by its pooled within-style standard deviation
//      (a diagonal linear discriminant); a confusion matrix with the accuracy and the chance level
//      (the share of the most frequent style, what always guessing it would score).
// Feature p of a sample = dof * n + source, as in the emotion model (analysis.hpp).
#pragma once

#include "dataset.hpp"
#include "group_validation.hpp"

#include <Eigen/Core>

#include <string>
#include <vector>

namespace anechoic {

struct ActorValidationOptions {
    // What a fold holds out: "actor" (new actors, the default), "take" (new recordings of the same
    // actors, e.g. Bandai's one actor: take 001 against take 002) or "file" (every file its own fold).
    std::string groupBy = "actor";
    int minSources = 1;
    int maxSources = 8;
    int classifySources = 3;       // n of the classification (the analysis's --sources)
    bool positive = false;         // the anechoic model with non-negative weights
    SeparationOptions separation;  // restarts, iterations, seed, threads, periodic
    std::uint64_t fastIcaSeed = 1;
    double tolerance = 0.005;  // (b): within half a percentage point of the best
    std::function<bool(const GroupValidationProgress&)> progress;
    // Every cell computed apart (actorValidationCell with these options, e.g. by the page's
    // workers): joined instead of computed, to the same result bit for bit.
    std::vector<GroupValidationCell> cells;
};

struct StyleConfusion {
    int sources = 0;
    std::vector<std::string> styles;  // neutral first, then in order of first appearance
    Eigen::MatrixXi counts;           // [true style][predicted style]
    int samples = 0;
    double accuracy = 0;  // correct / samples
    double chance = 0;    // the largest style's share of the samples
    std::string classifier = "nearest style mean, weights scaled by the pooled within-style SD (diagonal LDA)";
};

struct ActorValidation {
    bool done = false;
    std::string groupBy = "actor";
    std::string reason;               // why not done (fewer than 2 actors, a trial without an actor, ...)
    std::vector<std::string> actors;  // the groups (actors, takes or files), one fold each
    GroupValidationResult curves;     // [method] = Pca, FastIca, anechoic
    int chosenSources = -1;           // (b), from the anechoic held-out curve
    std::string chosenRule;           // the rule in words, with the numbers
    StyleConfusion confusion;
    bool cancelled = false;
};

// On the rows of X: sample s has rows s * dofs .. s * dofs + dofs - 1 (dataset.hpp's layout),
// actorOfSample (the group: actor, take or file, as options.groupBy names it) and styleOfSample
// one per sample. Never throws for data that cannot be
// validated (done = false with the reason); throws std::invalid_argument for bad arguments (and for
// options.cells that are not this validation's).
ActorValidation validateAcrossActors(const Eigen::MatrixXd& X, int dofs, const std::vector<std::string>& actorOfSample,
                                     const std::vector<std::string>& styleOfSample, const std::string& neutralStyle,
                                     const ActorValidationOptions& options);

// The validation as cells to compute apart (e.g. one per worker, in any order, then joined by
// validateAcrossActors with options.cells): how many, or none with the reason validateAcrossActors
// would give; and cell `index` alone (throws std::invalid_argument when there are none).
struct ActorValidationCells {
    int count = 0;
    std::string reason;
};
ActorValidationCells actorValidationCells(const Eigen::MatrixXd& X, int dofs,
                                          const std::vector<std::string>& actorOfSample,
                                          const std::vector<std::string>& styleOfSample,
                                          const ActorValidationOptions& options);
GroupValidationCell actorValidationCell(const Eigen::MatrixXd& X, int dofs,
                                        const std::vector<std::string>& actorOfSample,
                                        const std::vector<std::string>& styleOfSample,
                                        const ActorValidationOptions& options, int index);

// The same on a dataset: groups (options.groupBy: the label's actor or take, or the file name)
// and styles from its trials' labels. Throws std::invalid_argument for an unknown groupBy.
ActorValidation validateAcrossActors(const Dataset& data, const ActorValidationOptions& options);

}  // namespace anechoic
