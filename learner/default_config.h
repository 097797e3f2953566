// The run the learner does when no --config is given: deploy/configs/quick.pbtxt, compiled in.
#pragma once

namespace fishrl {
extern const char* const kDefaultConfigText;
}
