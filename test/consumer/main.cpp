// Uses the installed package: digitize the unit sphere, build its digital surface, check it.
#include <dlap/surface/digital_surface.h>
#include <dlap/volume/digitization.h>
#include <dlap/shapes/implicit_shapes.h>

#include <iostream>

int main() {
  const dlap::Sphere_shape sphere;
  const dlap::Digital_surface surface(dlap::gauss_digitize(sphere, 0.2));
  const long chi = dlap::euler_characteristic(surface.mesh());
  std::cout << "consumer: unit sphere at h = 0.2 has " << surface.number_of_surfels()
            << " surfels, Euler characteristic " << chi << std::endl;
  return surface.number_of_surfels() == 486 && chi == 2 ? 0 : 1;
}
