<!--
  The sandwich kitchen: a table with a plate, six toy-food ingredients, a butter dish, and a knife
  and a spatula standing in their holders. The Franka FR3 is attached by
  colada.envs.kitchen.scene.build_model() from the MJCF that ships in the franky-sim package.

  Collision bits (contype is a geom's own bit, conaffinity the bits it touches, kept symmetric):
    1 robot   2 food   4 fixed (table, plate, holders, dish)   8 tool bodies   16 tool blades
  Food touches the robot, food and the fixed things; tool bodies (handle and collar) touch the
  robot and the fixed things; blades touch only the fixed things (a knife goes through food, and a
  careless tool still strikes the plate or the table). Table top is z = 0.
-->
<mujoco model="colada_kitchen">
    <compiler angle="radian"/>
    <option timestep="0.002" integrator="implicitfast" cone="elliptic" impratio="10"/>
    <visual>
        <global offwidth="640" offheight="480"/>
        <headlight ambient="0.45 0.45 0.45" diffuse="0.55 0.55 0.55"/>
    </visual>

    <asset>
        <texture name="floor_tex" type="2d" builtin="checker" rgb1="0.55 0.55 0.58" rgb2="0.5 0.5 0.53"
                 width="64" height="64"/>
        <material name="floor_mat" texture="floor_tex" texrepeat="8 8"/>
        <material name="table_mat" rgba="0.72 0.58 0.42 1"/>
        <material name="plate_mat" rgba="0.95 0.95 0.97 1"/>
        <material name="bread_mat" rgba="0.80 0.58 0.30 1"/>
        <material name="crust_mat" rgba="0.55 0.34 0.14 1"/>
        <material name="ham_mat" rgba="0.93 0.55 0.60 1"/>
        <material name="cheese_mat" rgba="1.0 0.85 0.10 1"/>
        <material name="lettuce_mat" rgba="0.35 0.75 0.25 1"/>
        <material name="tomato_mat" rgba="0.88 0.15 0.12 1"/>
        <material name="butter_mat" rgba="1.0 0.93 0.55 1"/>
        <material name="dish_mat" rgba="0.55 0.75 0.90 1"/>
        <material name="holder_mat" rgba="0.25 0.25 0.28 1"/>
        <material name="steel_mat" rgba="0.78 0.80 0.83 1"/>
        <material name="handle_mat" rgba="0.15 0.15 0.15 1"/>
        <material name="spatula_mat" rgba="0.20 0.45 0.85 1"/>
    </asset>

    <default>
        <default class="fixed">
            <geom contype="4" conaffinity="27" condim="3" friction="1.0 0.02 0.002" group="2"/>
        </default>
        <default class="food">
            <geom type="box" contype="2" conaffinity="7" condim="4" friction="1.2 0.02 0.002"
                  solref="0.01 1" solimp="0.95 0.99 0.001" group="2"/>
        </default>
        <default class="tool">
            <geom type="box" contype="8" conaffinity="5" condim="4" friction="1.2 0.02 0.002" group="2"/>
        </default>
        <default class="blade">
            <geom type="box" contype="16" conaffinity="4" condim="3" group="2" material="steel_mat"/>
        </default>
        <default class="look">
            <geom contype="0" conaffinity="0" group="2" mass="0"/>
        </default>
    </default>

    <worldbody>
        <light pos="0 0.6 1.6" dir="0 0 -1" diffuse="0.5 0.5 0.5" castshadow="false"/>
        <geom name="floor" type="plane" size="2 2 0.1" pos="0 0 -0.75" material="floor_mat"
              contype="0" conaffinity="0"/>
        <body name="table">
            <geom name="table_top" class="fixed" type="box" size="0.55 0.45 0.02" pos="0 0.5 -0.02"
                  material="table_mat"/>
        </body>

        <camera name="front" pos="0 1.35 0.55" xyaxes="-1 0 0 0 -0.5982 0.8014" fovy="45"/>
        <camera name="top" pos="0 0.62 1.0" xyaxes="1 0 0 0 1 0" fovy="45"/>

        <!-- Fixed things; a reset moves them (body_pos) by a few millimetres. -->
        <body name="plate" pos="0 0.63 0">
            <!-- A box collides with the boxes of food at four corners; a cylinder only at one point. -->
            <geom name="plate_col" class="fixed" type="box" size="0.062 0.062 0.006" pos="0 0 0.006"
                  group="3"/>
            <geom class="look" type="cylinder" size="0.075 0.006" pos="0 0 0.006" material="plate_mat"/>
        </body>
        <body name="butter-dish" pos="-0.2 0.78 0">
            <geom name="butter-dish_col" class="fixed" type="box" size="0.05 0.04 0.008" pos="0 0 0.008"
                  material="dish_mat"/>
            <geom name="butter_block" class="look" type="box" size="0.032 0.025 0.006" pos="0 0 0.022"
                  material="butter_mat"/>
        </body>
        <!-- Holders: four walls around a socket the tool's blade stands in; its collar rests on top. -->
        <body name="spatula-holder" pos="-0.05 0.78 0">
            <geom class="fixed" type="box" size="0.006 0.034 0.028" pos="0.034 0 0.028" material="holder_mat"/>
            <geom class="fixed" type="box" size="0.006 0.034 0.028" pos="-0.034 0 0.028" material="holder_mat"/>
            <geom class="fixed" type="box" size="0.028 0.006 0.028" pos="0 0.028 0.028" material="holder_mat"/>
            <geom class="fixed" type="box" size="0.028 0.006 0.028" pos="0 -0.028 0.028" material="holder_mat"/>
        </body>
        <body name="knife-holder" pos="0.1 0.78 0">
            <geom class="fixed" type="box" size="0.006 0.05 0.028" pos="0.016 0 0.028" material="holder_mat"/>
            <geom class="fixed" type="box" size="0.006 0.05 0.028" pos="-0.016 0 0.028" material="holder_mat"/>
            <geom class="fixed" type="box" size="0.01 0.006 0.028" pos="0 0.044 0.028" material="holder_mat"/>
            <geom class="fixed" type="box" size="0.01 0.006 0.028" pos="0 -0.044 0.028" material="holder_mat"/>
        </body>

        <!-- Toy food: every piece fits between the Franka hand's fingers (8 cm open) and is at least
             12 mm thick, so the finger pads (17 mm tall) meet it over a centimetre of height. -->
        <body name="bottom-bread" pos="-0.22 0.465 0.007">
            <freejoint name="bottom-bread"/>
            <geom name="bottom-bread_col" class="food" size="0.03 0.03 0.007" mass="0.03" material="bread_mat"/>
            <geom class="look" type="box" size="0.031 0.031 0.0065" material="crust_mat"/>
        </body>
        <body name="top-bread" pos="-0.22 0.63 0.007">
            <freejoint name="top-bread"/>
            <geom name="top-bread_col" class="food" size="0.03 0.03 0.007" mass="0.03" material="bread_mat"/>
            <geom class="look" type="box" size="0.031 0.031 0.0065" material="crust_mat"/>
        </body>
        <body name="ham" pos="0.21 0.465 0.006">
            <freejoint name="ham"/>
            <geom name="ham_col" class="food" size="0.027 0.027 0.006" mass="0.02" rgba="0 0 0 0"/>
            <geom class="look" type="cylinder" size="0.032 0.006" material="ham_mat"/>
        </body>
        <body name="cheese" pos="0.21 0.63 0.006">
            <freejoint name="cheese"/>
            <geom name="cheese_col" class="food" size="0.028 0.028 0.006" mass="0.02" material="cheese_mat"/>
        </body>
        <body name="lettuce" pos="-0.075 0.465 0.006">
            <freejoint name="lettuce"/>
            <geom name="lettuce_col" class="food" size="0.027 0.027 0.006" mass="0.015" rgba="0 0 0 0"/>
            <geom class="look" type="ellipsoid" size="0.034 0.032 0.007" material="lettuce_mat"/>
        </body>
        <body name="tomato" pos="0.07 0.465 0.006">
            <freejoint name="tomato"/>
            <geom name="tomato_col" class="food" size="0.024 0.024 0.006" mass="0.02" rgba="0 0 0 0"/>
            <geom class="look" type="cylinder" size="0.029 0.006" material="tomato_mat"/>
        </body>

        <!-- Tools: the body origin is the grasp point on the handle; the collar rests on the holder's
             walls and the blade hangs in its socket. -->
        <body name="knife" pos="0.1 0.78 0.088">
            <freejoint name="knife"/>
            <geom name="knife_handle" class="tool" size="0.01 0.01 0.028" mass="0.04" material="handle_mat"/>
            <geom name="knife_collar" class="tool" size="0.024 0.03 0.002" pos="0 0 -0.03" mass="0.01"
                  material="handle_mat"/>
            <geom name="knife_blade" class="blade" size="0.0015 0.03 0.024" pos="0 0 -0.056" mass="0.02"/>
        </body>
        <body name="spatula" pos="-0.05 0.78 0.088">
            <freejoint name="spatula"/>
            <geom name="spatula_handle" class="tool" size="0.01 0.01 0.028" mass="0.04" material="spatula_mat"/>
            <geom name="spatula_collar" class="tool" size="0.042 0.02 0.002" pos="0 0 -0.03" mass="0.01"
                  material="spatula_mat"/>
            <geom name="spatula_stem" class="look" type="cylinder" size="0.004 0.02" pos="0 0 -0.05"
                  material="steel_mat"/>
            <geom name="spatula_blade" class="blade" size="0.02 0.014 0.002" pos="0 0 -0.076" mass="0.01"/>
        </body>

        <!-- Effects drawn on the stack by the scene: a butter layer and a cut line. -->
        <body name="butter-layer" mocap="true" pos="0 0 -0.5">
            <geom name="butter_layer" class="look" type="box" size="0.028 0.028 0.0012" material="butter_mat"/>
        </body>
        <body name="cut-mark" mocap="true" pos="0 0 -0.5">
            <geom name="cut_mark" class="look" type="box" size="0.0015 0.034 0.0015" rgba="0.3 0.15 0.05 1"/>
        </body>
    </worldbody>

</mujoco>
