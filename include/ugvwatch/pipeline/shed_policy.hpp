// What the pipeline gives up when a cycle cannot be processed in time (docs/design.md, "Policies").
#pragma once

namespace ugvwatch::pipeline {

enum class ShedPolicy { drop_oldest, drop_newest, laser_only };

}  // namespace ugvwatch::pipeline
