<!--
  The sandwich kitchen: Meta-World's Sawyer on Meta-World's table, with a plate, six ingredients,
  a butter dish, and a knife and a spatula standing in holders.

  Loaded by colada.envs.kitchen.scene.build_model(), which fills in the absolute path of the
  installed metaworld/assets folder and the Sawyer (metaworld/assets/objects/assets/xyz_base.xml,
  plus a wrist camera in the hand) where the braces say.

  Collision bits: bit 1 is Meta-World's (arm, fingers, table); bit 2 is food. Food collides with
  food, the plate and the table (the loader adds bit 2 to the table's conaffinity), not with the
  fingers: a held ingredient is carried by a grasp-assist weld, so finger contacts would only add
  jitter. Tools are mocap bodies (no collisions): they are attachments that ride on the hand.
  Table top is z = 0.
-->
<mujoco model="colada_kitchen">
    <compiler meshdir="{MW}/sawyer_xyz/" texturedir="{MW}/sawyer_xyz/"/>
    <include file="{MW}/scene/basic_scene.xml"/>
    <include file="{MW}/objects/assets/xyz_base_dependencies.xml"/>

    <asset>
        <material name="plate_mat" rgba="0.95 0.95 0.97 1" specular="0.4" shininess="0.4"/>
        <material name="bread_mat" rgba="0.78 0.55 0.28 1" specular="0" shininess="0"/>
        <material name="crust_mat" rgba="0.55 0.34 0.14 1"/>
        <material name="ham_mat" rgba="0.93 0.55 0.60 1"/>
        <material name="cheese_mat" rgba="1.0 0.85 0.10 1" specular="0.2"/>
        <material name="lettuce_mat" rgba="0.35 0.75 0.25 1"/>
        <material name="tomato_mat" rgba="0.88 0.15 0.12 1"/>
        <material name="butter_mat" rgba="1.0 0.93 0.55 1"/>
        <material name="dish_mat" rgba="0.55 0.75 0.90 1"/>
        <material name="holder_mat" rgba="0.25 0.25 0.28 1"/>
        <material name="steel_mat" rgba="0.78 0.80 0.83 1" specular="0.8" shininess="0.8"/>
        <material name="handle_mat" rgba="0.15 0.15 0.15 1"/>
        <material name="spatula_mat" rgba="0.20 0.45 0.85 1"/>
    </asset>

    <default>
        <default class="food">
            <geom type="box" contype="2" conaffinity="2" condim="3" friction="1.2 0.02 0.002"
                  solref="0.01 1" solimp="0.95 0.99 0.001" density="400" group="2"/>
        </default>
        <default class="food_viz">
            <geom contype="0" conaffinity="0" group="1" mass="0"/>
        </default>
        <default class="prop">
            <geom contype="0" conaffinity="0" group="1"/>
        </default>
    </default>

    <worldbody>
        {SAWYER}

        <camera name="front" pos="0 1.32 0.55" xyaxes="-1 0 0 0 -0.5982 0.8014" fovy="45"/>
        <camera name="top" pos="0 0.63 1.0" xyaxes="1 0 0 0 1 0" fovy="45"/>

        <!-- The plate is static; the loader moves it (body_pos) when a reset randomizes it. -->
        <body name="plate" pos="0 0.63 0">
            <geom name="plate_col" type="box" size="0.065 0.065 0.006" pos="0 0 0.006" contype="0"
                  conaffinity="3" condim="3" friction="1.2 0.02 0.002" group="3" rgba="1 1 1 0.3"/>
            <geom name="plate_viz" class="prop" type="cylinder" size="0.085 0.006" pos="0 0 0.006"
                  material="plate_mat"/>
            <geom name="plate_rim" class="prop" type="cylinder" size="0.09 0.003" pos="0 0 0.009"
                  rgba="0.85 0.85 0.9 1"/>
        </body>

        <body name="bottom-bread" pos="-0.22 0.465 0.008">
            <freejoint name="bottom-bread"/>
            <inertial pos="0 0 0" mass="0.04" diaginertia="2.8e-5 2.8e-5 5.4e-5"/>
            <geom name="bottom-bread_col" class="food" size="0.045 0.045 0.008" material="bread_mat"/>
            <geom class="food_viz" type="box" size="0.047 0.047 0.0075" material="crust_mat"/>
        </body>
        <body name="top-bread" pos="-0.22 0.63 0.008">
            <freejoint name="top-bread"/>
            <inertial pos="0 0 0" mass="0.04" diaginertia="2.8e-5 2.8e-5 5.4e-5"/>
            <geom name="top-bread_col" class="food" size="0.045 0.045 0.008" material="bread_mat"/>
            <geom class="food_viz" type="box" size="0.047 0.047 0.0075" material="crust_mat"/>
        </body>
        <body name="ham" pos="0.21 0.465 0.004">
            <freejoint name="ham"/>
            <inertial pos="0 0 0" mass="0.04" diaginertia="2.8e-5 2.8e-5 5.4e-5"/>
            <geom name="ham_col" class="food" size="0.036 0.036 0.004" rgba="0.93 0.55 0.60 0"/>
            <geom class="food_viz" type="cylinder" size="0.046 0.004" material="ham_mat"/>
        </body>
        <body name="cheese" pos="0.21 0.63 0.003">
            <freejoint name="cheese"/>
            <inertial pos="0 0 0" mass="0.04" diaginertia="2.8e-5 2.8e-5 5.4e-5"/>
            <geom name="cheese_col" class="food" size="0.042 0.042 0.003" material="cheese_mat"/>
        </body>
        <body name="lettuce" pos="-0.075 0.465 0.004">
            <freejoint name="lettuce"/>
            <inertial pos="0 0 0" mass="0.04" diaginertia="2.8e-5 2.8e-5 5.4e-5"/>
            <geom name="lettuce_col" class="food" size="0.036 0.036 0.004" rgba="0.35 0.75 0.25 0"/>
            <geom class="food_viz" type="ellipsoid" size="0.05 0.046 0.005" material="lettuce_mat"/>
        </body>
        <body name="tomato" pos="0.07 0.465 0.005">
            <freejoint name="tomato"/>
            <inertial pos="0 0 0" mass="0.04" diaginertia="2.8e-5 2.8e-5 5.4e-5"/>
            <geom name="tomato_col" class="food" size="0.028 0.028 0.005" rgba="0.88 0.15 0.12 0"/>
            <geom class="food_viz" type="cylinder" size="0.038 0.005" material="tomato_mat"/>
        </body>

        <body name="butter-dish" pos="-0.2 0.77 0">
            <geom class="prop" type="box" size="0.055 0.045 0.008" pos="0 0 0.008" material="dish_mat"/>
            <geom name="butter_block" class="prop" type="box" size="0.035 0.028 0.006" pos="0 0 0.022"
                  material="butter_mat"/>
        </body>
        <body name="spatula-holder" pos="-0.07 0.77 0">
            <geom class="prop" type="box" size="0.03 0.03 0.04" pos="0 0 0.04" material="holder_mat"/>
        </body>
        <body name="knife-holder" pos="0.08 0.77 0">
            <geom class="prop" type="box" size="0.02 0.04 0.04" pos="0 0 0.04" material="holder_mat"/>
        </body>

        <!-- Tools: the body origin is the grasp point on the handle; the working end hangs below. -->
        <body name="knife" mocap="true" pos="0.08 0.77 0.085">
            <geom class="prop" type="box" size="0.011 0.011 0.03" material="handle_mat"/>
            <geom name="knife_blade" class="prop" type="box" size="0.0015 0.03 0.025" pos="0 0 -0.055"
                  material="steel_mat"/>
        </body>
        <body name="spatula" mocap="true" pos="-0.07 0.77 0.085">
            <geom class="prop" type="box" size="0.01 0.01 0.03" material="spatula_mat"/>
            <geom class="prop" type="cylinder" size="0.004 0.02" pos="0 0 -0.05" material="steel_mat"/>
            <geom name="spatula_blade" class="prop" type="box" size="0.022 0.016 0.003" pos="0 0 -0.075"
                  material="steel_mat"/>
        </body>

        <!-- Effects: a butter layer and a cut line, placed on the stack by the scene. -->
        <body name="butter-layer" mocap="true" pos="0 0 -0.5">
            <geom name="butter_layer" class="prop" type="box" size="0.04 0.04 0.0012" material="butter_mat"/>
        </body>
        <body name="cut-mark" mocap="true" pos="0 0 -0.5">
            <geom name="cut_mark" class="prop" type="box" size="0.0015 0.05 0.0015" rgba="0.3 0.15 0.05 1"/>
        </body>
    </worldbody>

    <actuator>
        <position ctrllimited="true" ctrlrange="-1 1" joint="r_close" kp="400" user="1"/>
        <position ctrllimited="true" ctrlrange="-1 1" joint="l_close" kp="400" user="1"/>
    </actuator>
    <equality>
        <weld name="hand_mocap" body1="mocap" body2="hand" solref="0.02 1"/>
        <weld name="grasp_bottom-bread" body1="hand" body2="bottom-bread" active="false" solref="0.01 1"/>
        <weld name="grasp_top-bread" body1="hand" body2="top-bread" active="false" solref="0.01 1"/>
        <weld name="grasp_ham" body1="hand" body2="ham" active="false" solref="0.01 1"/>
        <weld name="grasp_cheese" body1="hand" body2="cheese" active="false" solref="0.01 1"/>
        <weld name="grasp_lettuce" body1="hand" body2="lettuce" active="false" solref="0.01 1"/>
        <weld name="grasp_tomato" body1="hand" body2="tomato" active="false" solref="0.01 1"/>
    </equality>
</mujoco>
