// The subsection name shared by the particle_system*.cc files of source/particles/ that
// parse and check `subsection Particles` (a private header).
#pragma once

#include <string>

namespace vofdem
{
  namespace ParticleSystemInternal
  {
    const std::string where_particles = "subsection Particles";
  } // namespace ParticleSystemInternal
} // namespace vofdem
