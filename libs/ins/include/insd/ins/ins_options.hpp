// The declared options of position_model = "ins" (key, type, range, default, meaning), the table
// the runtime validates configs against, and their reading into InsParams.
#pragma once

#include <toml++/toml.h>

#include "insd/ins/ins_params.hpp"
#include "insd/options.hpp"
#include "insd/site_info.hpp"
#include "insd/status.hpp"

namespace insd::ins {

// The declared options of position_model = "ins".
insd::OptionTable ins_options();

// Reads the options present in `t` over the defaults in `p`; rejects values the declared ranges
// do not allow (the runtime validates first, code-built configs may not). The vehicle decides the
// motion models left at "auto" (nhc, course_heading): only a ground vehicle gets them.
insd::Status load_ins_params(const toml::table& t, insd::VehicleKind vehicle, InsParams& p);

}  // namespace insd::ins
