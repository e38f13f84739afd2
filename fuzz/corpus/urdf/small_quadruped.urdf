<robot name="small"><link name="t"><collision><geometry><box size="0.5 0.2 0.1"/></geometry></collision></link>
<joint name="a1" type="revolute"><parent link="t"/><child link="ah"/><origin xyz="0.2 0.1 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<link name="ah"/>
<joint name="a2" type="revolute"><parent link="ah"/><child link="at"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="at"><collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><box size="0.02 0.02 0.2"/></geometry></collision></link>
<joint name="a3" type="revolute"><parent link="at"/><child link="as"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="as"><collision><geometry><cylinder radius="0.01" length="0.2"/></geometry></collision></link>
<joint name="af" type="fixed"><parent link="as"/><child link="afoot"/><origin xyz="0 0 -0.2"/></joint>
<link name="afoot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="b1" type="revolute"><parent link="t"/><child link="bh"/><origin xyz="0.2 -0.1 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<link name="bh"/>
<joint name="b2" type="revolute"><parent link="bh"/><child link="bt"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="bt"><collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><box size="0.02 0.02 0.2"/></geometry></collision></link>
<joint name="b3" type="revolute"><parent link="bt"/><child link="bs"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="bs"><collision><geometry><cylinder radius="0.01" length="0.2"/></geometry></collision></link>
<joint name="bf" type="fixed"><parent link="bs"/><child link="bfoot"/><origin xyz="0 0 -0.2"/></joint>
<link name="bfoot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="c1" type="revolute"><parent link="t"/><child link="ch"/><origin xyz="-0.2 0.1 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<link name="ch"/>
<joint name="c2" type="revolute"><parent link="ch"/><child link="ct"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="ct"><collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><box size="0.02 0.02 0.2"/></geometry></collision></link>
<joint name="c3" type="revolute"><parent link="ct"/><child link="cs"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="cs"><collision><geometry><cylinder radius="0.01" length="0.2"/></geometry></collision></link>
<joint name="cf" type="fixed"><parent link="cs"/><child link="cfoot"/><origin xyz="0 0 -0.2"/></joint>
<link name="cfoot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
<joint name="d1" type="revolute"><parent link="t"/><child link="dh"/><origin xyz="-0.2 -0.1 0"/><axis xyz="1 0 0"/><limit lower="-1" upper="1" effort="1" velocity="1"/></joint>
<link name="dh"/>
<joint name="d2" type="revolute"><parent link="dh"/><child link="dt"/><origin xyz="0 0 0"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="dt"><collision><origin xyz="0 0 -0.1" rpy="0 0 0"/><geometry><box size="0.02 0.02 0.2"/></geometry></collision></link>
<joint name="d3" type="revolute"><parent link="dt"/><child link="ds"/><origin xyz="0 0 -0.2"/><axis xyz="0 1 0"/><limit lower="-3" upper="3" effort="1" velocity="1"/></joint>
<link name="ds"><collision><geometry><cylinder radius="0.01" length="0.2"/></geometry></collision></link>
<joint name="df" type="fixed"><parent link="ds"/><child link="dfoot"/><origin xyz="0 0 -0.2"/></joint>
<link name="dfoot"><collision><geometry><sphere radius="0.02"/></geometry></collision></link>
</robot>
