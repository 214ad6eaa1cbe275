# The tofir material library (docs/architecture.md). Scenarios and generators refer to these by
# name. Each entry:
#   name             unique name (no '#': "<material>#<object>" names derived materials)
#   class            semantic class written into class images (scenes/world/material.h)
#   reflectance_nir  Lambertian albedo at 850 nm, [0, 1]
#   emissivity       LWIR (7.5-13 um) emissivity, [0, 1]
#   specularity_lwir fraction of the LWIR reflection that is mirror-like, [0, 1], default 0
#   temperature      fixed | air | rock | skin | clothing
#   temperature_c    surface temperature in Celsius (only and required with `fixed`)
#   offset_K         added to the air/rock/skin/clothing temperature, default 0
#   variation_K      amplitude of spatial temperature noise, default 0
#   insulation       clothing only: 0 = at skin temperature, 1 = at air temperature
#
# Emissivities follow the reference values of docs/references.md: skin 0.98, textiles ~0.90, black cloth
# 0.98, oil paint 0.94, concrete 0.92, slate/rock 0.90-0.97, polished aluminium 0.05-0.09, rusted
# steel 0.7-0.95, glass 0.97 (opaque and mirror-like in LWIR), water 0.96. Oxidised/painted
# steel 0.8, galvanised sheet ~0.25, rubber 0.94-0.95, PVC 0.92, wood 0.90, anodised
# aluminium ~0.8. NIR reflectances are typical 850 nm albedos: dark rock 0.2-0.35, wet surfaces
# darker than dry, vegetation high (red edge), retro-reflective tape high, black rubber ~0.05.
materials:
  # --- Mine: rock, floor, water -------------------------------------------------------------
  - name: rock                 # slate / hard rock walls and roof
    class: rock
    reflectance_nir: 0.30
    emissivity: 0.93
    temperature: rock
    variation_K: 0.8
  - name: shotcrete
    class: rock
    reflectance_nir: 0.40
    emissivity: 0.93
    temperature: rock
    variation_K: 0.4
  - name: muck                 # broken rock of muck piles, freshly blasted: slightly warmer
    class: rock
    reflectance_nir: 0.28
    emissivity: 0.93
    temperature: rock
    offset_K: 0.5
    variation_K: 1.0
  - name: concrete
    class: wall
    reflectance_nir: 0.45
    emissivity: 0.92
    temperature: air
    variation_K: 0.3
  - name: wet_floor            # wet compacted floor; evaporation keeps it below rock temperature
    class: floor
    reflectance_nir: 0.15
    emissivity: 0.95
    temperature: rock
    offset_K: -0.5
    variation_K: 0.4
  - name: mud
    class: floor
    reflectance_nir: 0.12
    emissivity: 0.96
    temperature: rock
    offset_K: -0.8
    variation_K: 0.3
  - name: puddle_water
    class: floor
    reflectance_nir: 0.04
    emissivity: 0.96
    specularity_lwir: 0.9
    temperature: rock
    offset_K: -1.0

  # --- Mine: supports and infrastructure ------------------------------------------------------
  - name: steel_support        # oxidised steel arch sets
    class: support
    reflectance_nir: 0.25
    emissivity: 0.80
    temperature: air
  - name: timber               # timber sets and sleepers
    class: support
    reflectance_nir: 0.45
    emissivity: 0.90
    temperature: air
  - name: rusted_steel         # rails, old brackets
    class: infrastructure
    reflectance_nir: 0.20
    emissivity: 0.85
    temperature: air
  - name: bolt_steel           # roof bolt plates
    class: infrastructure
    reflectance_nir: 0.30
    emissivity: 0.80
    temperature: rock
  - name: galvanised_mesh      # weld mesh on the roof
    class: infrastructure
    reflectance_nir: 0.45
    emissivity: 0.30
    # Diffuse in LWIR at pixel scale: the wires are round (drawn as flat 6 mm ribbons), and a
    # cylinder's normals sweep 180 deg across its width, so its mirror image is the surroundings
    # over a wide fan, averaged within the pixel (footprint 4 mm at 3 m); the dull, dusty
    # weathered zinc of a mine roof scatters too. That average is the diffuse term's
    # surroundings, so no mirror ray (specularity 0).
    specularity_lwir: 0.0
    temperature: rock
  - name: galvanised_duct      # ventilation duct, carrying cooler intake air
    class: infrastructure
    reflectance_nir: 0.55
    emissivity: 0.25
    specularity_lwir: 0.6
    temperature: air
    offset_K: -2.0
  - name: polished_aluminium
    class: other
    reflectance_nir: 0.80
    emissivity: 0.07
    specularity_lwir: 0.9
    temperature: air
  - name: rubber_cable         # power cables, warmed by their current
    class: infrastructure
    reflectance_nir: 0.05
    emissivity: 0.94
    temperature: air
    offset_K: 1.0
  - name: pvc_pipe             # compressed-air line
    class: infrastructure
    reflectance_nir: 0.50
    emissivity: 0.92
    temperature: air
    offset_K: -0.5
  - name: steel_pipe           # service water line
    class: infrastructure
    reflectance_nir: 0.30
    emissivity: 0.80
    temperature: air
    offset_K: -1.5
  - name: lamp_glass           # fluorescent tube diffuser (hot)
    class: lamp
    reflectance_nir: 0.85
    emissivity: 0.92
    specularity_lwir: 0.5
    temperature: fixed
    temperature_c: 55
  - name: lamp_housing
    class: lamp
    reflectance_nir: 0.60
    emissivity: 0.90
    temperature: air
    offset_K: 6.0

  # --- People ------------------------------------------------------------------------------------
  - name: skin                 # surface ~33-34 C (kSkin)
    class: person
    reflectance_nir: 0.55
    emissivity: 0.98
    temperature: skin
    variation_K: 0.5
  - name: hair
    class: person
    reflectance_nir: 0.30
    emissivity: 0.96
    temperature: clothing
    insulation: 0.55
  - name: overalls
    class: person
    reflectance_nir: 0.45
    emissivity: 0.90
    temperature: clothing
    insulation: 0.55
    variation_K: 0.4
  - name: reflective_vest      # retro-reflective tape: bright in NIR
    class: person
    reflectance_nir: 0.85
    emissivity: 0.90
    temperature: clothing
    insulation: 0.65
  - name: office_wear
    class: person
    reflectance_nir: 0.50
    emissivity: 0.90
    temperature: clothing
    insulation: 0.45
    variation_K: 0.3
  - name: coat                 # thick, well insulating: close to air temperature
    class: person
    reflectance_nir: 0.35
    emissivity: 0.92
    temperature: clothing
    insulation: 0.80
  - name: boots
    class: person
    reflectance_nir: 0.08
    emissivity: 0.95
    temperature: clothing
    insulation: 0.85
  - name: hard_hat_plastic
    class: accessory
    reflectance_nir: 0.70
    emissivity: 0.92
    temperature: clothing
    insulation: 0.85
  - name: cap_lamp             # LED cap lamp housing, warmed by its driver
    class: accessory
    reflectance_nir: 0.60
    emissivity: 0.90
    temperature: air
    offset_K: 8.0
  - name: tripod_aluminium     # anodised aluminium legs
    class: accessory
    reflectance_nir: 0.25
    emissivity: 0.80
    temperature: air
  - name: toolbox              # painted steel
    class: accessory
    reflectance_nir: 0.35
    emissivity: 0.90
    temperature: air

  # --- The vehicle carrying the rig ---------------------------------------------------------------
  - name: vehicle_paint        # yellow machine paint, warmed by the running machine
    class: vehicle
    reflectance_nir: 0.55
    emissivity: 0.94
    temperature: air
    offset_K: 3.0
  - name: vehicle_steel        # worn bucket and frame steel
    class: vehicle
    reflectance_nir: 0.25
    emissivity: 0.80
    temperature: air
    offset_K: 1.0
  - name: engine               # engine block and cover of a running machine (hot)
    class: vehicle
    reflectance_nir: 0.15
    emissivity: 0.90
    temperature: fixed
    temperature_c: 85
    variation_K: 5.0
  - name: exhaust              # exhaust pipe and muffler (hot)
    class: vehicle
    reflectance_nir: 0.10
    emissivity: 0.85
    temperature: fixed
    temperature_c: 180
    variation_K: 10.0
  - name: tyre_rubber
    class: vehicle
    reflectance_nir: 0.05
    emissivity: 0.95
    temperature: air
    offset_K: 4.0
  - name: cab_glass
    class: vehicle
    reflectance_nir: 0.10
    emissivity: 0.97
    specularity_lwir: 1.0
    temperature: air
  - name: robot_plastic        # office robot shell
    class: vehicle
    reflectance_nir: 0.65
    emissivity: 0.92
    temperature: air
    offset_K: 1.0
  - name: robot_motor          # office robot drive and battery bay (warm)
    class: vehicle
    reflectance_nir: 0.10
    emissivity: 0.90
    temperature: air
    offset_K: 15.0

  # --- Parked machinery (class machine, so class images tell it from the vehicle) ----------------
  - name: machine_paint
    class: machine
    reflectance_nir: 0.55
    emissivity: 0.94
    temperature: air
    offset_K: 2.0
  - name: machine_steel
    class: machine
    reflectance_nir: 0.25
    emissivity: 0.80
    temperature: air
  - name: machine_engine       # recently parked: still hot, cooling
    class: machine
    reflectance_nir: 0.15
    emissivity: 0.90
    temperature: fixed
    temperature_c: 70
    variation_K: 5.0
  - name: machine_exhaust
    class: machine
    reflectance_nir: 0.10
    emissivity: 0.85
    temperature: fixed
    temperature_c: 110
    variation_K: 8.0
  - name: machine_tyre
    class: machine
    reflectance_nir: 0.05
    emissivity: 0.95
    temperature: air
  - name: machine_glass
    class: machine
    reflectance_nir: 0.10
    emissivity: 0.97
    specularity_lwir: 1.0
    temperature: air

  # --- Office ----------------------------------------------------------------------------------
  - name: wall_paint
    class: wall
    reflectance_nir: 0.75
    emissivity: 0.94
    temperature: air
  - name: ceiling_tile         # warm air collects under the ceiling
    class: ceiling
    reflectance_nir: 0.80
    emissivity: 0.92
    temperature: air
    offset_K: 1.0
  - name: carpet
    class: floor
    reflectance_nir: 0.30
    emissivity: 0.95
    temperature: air
    offset_K: -0.5
  - name: desk_laminate
    class: furniture
    reflectance_nir: 0.55
    emissivity: 0.90
    temperature: air
  - name: desk_wood
    class: furniture
    reflectance_nir: 0.45
    emissivity: 0.90
    temperature: air
  - name: chair                # black fabric and plastic
    class: furniture
    reflectance_nir: 0.10
    emissivity: 0.95
    temperature: air
  - name: monitor              # running display (warm)
    class: electronics
    reflectance_nir: 0.05
    emissivity: 0.92
    temperature: air
    offset_K: 8.0
  - name: pc_case              # running computer (warm)
    class: electronics
    reflectance_nir: 0.10
    emissivity: 0.90
    temperature: air
    offset_K: 5.0
  - name: radiator             # hot-water radiator (hot)
    class: heater
    reflectance_nir: 0.80
    emissivity: 0.94
    temperature: fixed
    temperature_c: 55
  - name: window_glass         # outside is colder
    class: window
    reflectance_nir: 0.08
    emissivity: 0.97
    specularity_lwir: 1.0
    temperature: air
    offset_K: -4.0
  - name: door
    class: door
    reflectance_nir: 0.50
    emissivity: 0.90
    temperature: air
  - name: shelf                # painted steel shelving
    class: furniture
    reflectance_nir: 0.60
    emissivity: 0.90
    temperature: air
  - name: books
    class: furniture
    reflectance_nir: 0.50
    emissivity: 0.92
    temperature: air
  - name: plant_leaves         # transpiration keeps leaves below air temperature
    class: plant
    reflectance_nir: 0.50
    emissivity: 0.97
    temperature: air
    offset_K: -1.5
  - name: plant_pot
    class: plant
    reflectance_nir: 0.40
    emissivity: 0.92
    temperature: air
  - name: coffee_machine       # hot plate and boiler (hot)
    class: heater
    reflectance_nir: 0.20
    emissivity: 0.90
    temperature: fixed
    temperature_c: 60
  - name: ceiling_light        # LED panel (warm)
    class: lamp
    reflectance_nir: 0.85
    emissivity: 0.92
    temperature: fixed
    temperature_c: 38

  # --- Analytic scenes and calibration -------------------------------------------------------
  - name: matte_white          # a white test wall
    class: other
    reflectance_nir: 0.90
    emissivity: 0.92
    temperature: air
  - name: blackbody            # an ideal emitter (LWIR reference plate)
    class: other
    reflectance_nir: 0.50
    emissivity: 1.0
    temperature: air
  - name: target_paper         # checkerboard background
    class: calibration_target
    reflectance_nir: 0.80
    emissivity: 0.92
    temperature: air
  - name: target_ink           # checkerboard squares: darker in NIR, heated so warmer in LWIR
    class: calibration_target
    reflectance_nir: 0.10
    emissivity: 0.96
    temperature: air
    offset_K: 8.0
