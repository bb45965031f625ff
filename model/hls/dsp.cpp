#include "model/hls/dsp.h"

#include <algorithm>

#include <stdexcept>

namespace plensim::hls {

int dsp_per_instance(OperatorKind kind, const DspCosts& costs) {
    switch (kind) {
        case OperatorKind::float_multiply: return costs.float_multiply_dsp;
        case OperatorKind::float_add: return costs.float_add_dsp;
        case OperatorKind::float_divide: return costs.float_divide_dsp;
        case OperatorKind::fabric: return 0;
    }
    return 0;
}

int operator_instances(int per_iteration, bool pipelined, int ii, int copies) {
    if (per_iteration < 0) throw std::invalid_argument("operator_instances: negative operation count");
    if (ii < 1) throw std::invalid_argument("operator_instances: II must be at least 1");
    if (copies < 1) throw std::invalid_argument("operator_instances: copies must be at least 1");
    const int shared = pipelined ? (per_iteration + ii - 1) / ii : per_iteration;
    return shared * copies;
}

int loop_dsp(const std::vector<OperatorCount>& body, bool pipelined, int ii, int copies, const DspCosts& costs) {
    int dsp = 0;
    for (const OperatorCount& op : body) {
        const int side_by_side = op.most_in_one_step > 0 ? std::min(op.most_in_one_step, op.per_iteration) : op.per_iteration;
        dsp += operator_instances(pipelined ? op.per_iteration : side_by_side, pipelined, ii, copies) * dsp_per_instance(op.kind, costs);
    }
    return dsp;
}

}  // namespace plensim::hls
