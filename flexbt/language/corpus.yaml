# Phrasings of commands in the built-in cell (scene `cell`), English and simplified Chinese, as
# people type or say them, with the steps each must give: `flexbt bench words` parses each and
# reports the coverage. Written by hand, in varied styles (terse, polite, chatty, with fillers,
# particles and deictic words), not generated from the grammar. Unless a group says otherwise the
# robot is at home holding nothing, and has seen nothing.
#
# steps: skill argument, ... (navigate, perceive, grasp, place, inspect, change_tool); `stop`
# means the command stops and runs nothing. `nonsense` must be refused with nothing run.
groups:
  - steps: navigate station_a, perceive red_cup, grasp red_cup, navigate tray, place tray
    said:
      - pick up the red cup and put it on the tray
      - put the red cup on the tray
      - put the red cup in the tray
      - move the red cup to the tray
      - move the red cup onto the tray
      - take the red cup to the tray
      - carry the red cup to the tray
      - transfer the red cup into the tray
      - bring the red cup to the tray
      - deliver the red cup to the tray please
      - please move the red cup over to the tray
      - could you put the red cup in the tray?
      - can you place the red cup on the tray
      - would you mind putting the red cup on the tray
      - I'd like you to move the red cup to the tray
      - i need you to take the red cup to the tray
      - go ahead and put the red cup on the tray
      - grab the red cup, then drop it off on the tray
      - get the red cup and leave it on the tray
      - take the red mug to the tray
      - move the red cup from station a to the tray
      - take the red cup off station a and put it in the tray
      - pick the red cup up and set it down on the tray
      - Red cup to the tray, please.
      - red cup -> tray
      - put red_cup in tray
      - hey robot, put the red cup on the tray
      - okay, move the red cup to the tray now
      - carefully carry the red cup over to the tray
      - lift the red cup and place it in the tray
      - pick up the red cup. put it on the tray.
      - pick up the red cup; then place it into the tray
      - kindly transfer the red cup from station a to the tray
      - PUT THE RED CUP ON THE TRAY
      - put the cup on station a on the tray
      - 把红色杯子放到托盘上
      - 把红杯子放进托盘
      - 请把红色杯子放到托盘里
      - 把红杯子拿到托盘上
      - 把红色的杯子搬到托盘
      - 帮我把红杯子送到托盘
      - 麻烦把红色杯子移到托盘上
      - 把红杯子从A工位拿到托盘
      - 把红色杯子从工位A搬到托盘上
      - 拿起红色杯子，放到托盘上
      - 抓起红杯子然后放进托盘
      - 请你把红杯子放在托盘里
      - 能不能把红色杯子放到托盘上
      - 把红杯子移动到托盘
      - 红杯子放托盘
      - 红色杯子放到托盘
      - 把A站的红杯子放到托盘上

  - steps: navigate station_b, perceive blue_cup, grasp blue_cup, navigate bin_a, place bin_a
    said:
      - put the blue cup in bin a
      - move the blue cup to bin a
      - take the blue cup to bin a
      - place the blue cup into bin a
      - drop the blue cup in bin a
      - carry the blue cup over to bin a
      - could you move the blue cup from station b to bin a
      - grab the blue cup and drop it into bin a
      - please put the blue mug in bin_a
      - pick up the blue cup from station b and put it in bin a
      - the blue cup goes in bin a
      - blue cup into bin a please
      - transfer the cup on station b to bin a
      - get the blue cup, put it in bin a
      - i'd like the blue cup in bin a
      - 把蓝色杯子放到A料箱
      - 把蓝杯子放进料箱A
      - 请把蓝色的杯子放入A号料箱
      - 把蓝杯子从B工位拿到A料箱
      - 把B工位的杯子放到A号料箱里
      - 蓝杯子放到料箱A
      - 帮我把蓝色杯子搬到A料箱
      - 拿起蓝色杯子，然后放到A料箱里

  - steps: navigate station_a, perceive green_box, grasp green_box, navigate shelf_high, place shelf_high
    said:
      - put the green box on the high shelf
      - put the green box on the top shelf
      - move the green box to the upper shelf
      - place the green block on the top shelf
      - take the green box to the high shelf
      - could you carry the green cube over to the top shelf
      - put the green box on shelf high
      - put the green box on shelf_high
      - grab the green box and put it on the upper shelf
      - the green box goes on the top shelf please
      - transfer the green box from station a to the high shelf
      - move the green box up to the top shelf
      - 把绿色盒子放到上层货架
      - 把绿色方块放到上层货架上
      - 请把绿盒子搬到上层货架
      - 把绿色的盒子放在上层货架上面
      - 把绿色箱子移到上层货架
      - 拿起绿色盒子放到上层货架

  - steps: navigate station_a, perceive yellow_box, grasp yellow_box, navigate bin_b, place bin_b
    said:
      - put the yellow box in bin b
      - move the yellow box to bin b
      - drop the yellow box into bin b
      - take the yellow block to bin b
      - could you put the yellow box in bin b please
      - carry the yellow box to bin_b
      - pick up the yellow box and drop it in bin b
      - grab the yellow cube and put it into bin b
      - the yellow box goes into bin b
      - move the yellow box from station a to bin b
      - 把黄色盒子放到B料箱
      - 把黄盒子放进料箱B
      - 请把黄色的箱子放入B号料箱
      - 把黄色方块搬到B料箱里
      - 黄盒子放B料箱
      - 拿起黄色盒子，然后放进B料箱

  - steps: navigate station_b, perceive red_box, grasp red_box, navigate shelf_low, place shelf_low
    said:
      - put the red box on the low shelf
      - put the red box on the bottom shelf
      - move the red box to the lower shelf
      - take the red block to the bottom shelf
      - place the red box on shelf low
      - could you carry the red cube to the low shelf
      - grab the red box and put it on the bottom shelf
      - move the red box from station b to the low shelf
      - the red box goes on the lower shelf
      - put the box on station b on the low shelf
      - 把红色盒子放到下层货架
      - 把红盒子放在下层货架上
      - 请把红色方块搬到下层货架
      - 把B工位的红盒子移到下层货架
      - 把红色箱子放到下层货架上面
      - 拿起红盒子放到下层货架

  - steps: navigate station_a, perceive orange_cylinder, grasp orange_cylinder, navigate tray, place tray
    said:
      - put the orange cylinder on the tray
      - move the orange cylinder to the tray
      - take the orange can to the tray
      - drop the orange cylinder in the tray
      - could you place the orange can in the tray
      - carry the orange cylinder over to the tray
      - grab the orange cylinder and put it on the tray
      - the orange can goes in the tray
      - 把橙色圆柱放到托盘上
      - 把橙色圆柱体放进托盘
      - 请把橙色罐子搬到托盘里
      - 把橘色的圆柱放在托盘上
      - 拿起橙色圆柱放到托盘

  - steps: navigate station_b
    said:
      - go to station b
      - Go to Station B.
      - move to station b
      - drive to station b please
      - navigate to station_b
      - head to station b
      - head over to station b
      - go over to station b
      - could you go to station b
      - please drive over to station b
      - travel to station b
      - proceed to station b
      - i'd like you to go to station b
      - go to station b now
      - station b please
      - go station b
      - go to the b station
      - 去工位B
      - 移动到B工位
      - 请去B站
      - 到工位b
      - 前往B号工位
      - 开到B工位
      - 走到工位B
      - 麻烦你去一下B工位
      - 去B工作台

  - steps: navigate home
    context: {at: station_a}
    said:
      - go home
      - go back home
      - return to home
      - head home please
      - drive home
      - go to the home position
      - could you go home now
      - move to home
      - 回到原点
      - 回原点
      - 去起点
      - 请回到初始位置
      - 回家

  - steps: navigate tool_stand
    said:
      - go to the tool stand
      - drive to the tool stand
      - head over to the tool stand please
      - move to the tool stand
      - navigate to tool_stand
      - 去工具架
      - 到换刀台
      - 前往工具台
      - 请去工具站

  - steps: navigate shelf_high
    said:
      - go to the high shelf
      - go to the top shelf
      - drive to the upper shelf
      - head to shelf high
      - 去上层货架
      - 到上层货架那边

  - steps: navigate shelf_low
    said:
      - go to the low shelf
      - go to the bottom shelf
      - drive to the lower shelf
      - move to shelf_low
      - 去下层货架
      - 前往下层货架

  - steps: navigate tray
    said:
      - go to the tray
      - drive over to the tray
      - head to the tray please
      - 去托盘
      - 到托盘那里

  - steps: navigate station_a, perceive red_cup, grasp red_cup
    said:
      - pick up the red cup
      - grab the red cup
      - take the red cup
      - get the red cup
      - lift the red cup
      - pick the red cup up
      - pick up the red mug
      - could you pick up the red cup
      - please grab the red cup
      - i need you to pick up the red cup
      - grab hold of the red cup
      - pick up the red cup from station a
      - take the red cup off station a
      - collect the red cup
      - would you mind picking up the red cup
      - 拿起红色杯子
      - 抓红杯子
      - 拿红色的杯子
      - 请帮我拿起红杯子
      - 捡起红色杯子
      - 把红杯子拿起来
      - 从A工位拿红杯子
      - 抓取红色杯子

  - steps: navigate station_b, perceive blue_cup, grasp blue_cup
    said:
      - pick up the blue cup
      - grab the blue mug
      - take the cup on station b
      - get the blue cup from station b
      - could you lift the blue cup
      - 拿起蓝色杯子
      - 抓蓝杯子
      - 把B工位的杯子拿起来

  - steps: navigate station_b, perceive blue_cup
    said:
      - find the blue cup
      - look for the blue cup
      - locate the blue cup
      - search for the blue mug
      - look for the cup on station b
      - can you find the blue cup
      - where is the blue cup? find it
      - spot the blue cup
      - please locate the blue cup
      - 找蓝色杯子
      - 找到蓝杯子
      - 寻找蓝色的杯子
      - 帮我找一下蓝杯子
      - 看看B工位的杯子

  - steps: navigate station_a, perceive yellow_box, inspect yellow_box
    said:
      - inspect the yellow box
      - check the yellow box
      - examine the yellow block
      - inspect the yellow cube please
      - could you check the yellow box
      - quality check the yellow box
      - verify the yellow box
      - run an inspection on the yellow box
      - have a look and inspect the yellow box
      - inspect the yellow box on station a
      - 检查黄色盒子
      - 质检黄色的箱子
      - 检验黄盒子
      - 请检查一下黄色方块
      - 帮我检测黄色盒子

  - steps: navigate station_a, perceive green_box, grasp green_box, navigate home
    said:
      - bring me the green box
      - fetch the green block
      - bring the green box here
      - get me the green box
      - hand me the green box
      - could you bring me the green cube
      - please fetch the green box for me
      - bring over the green box
      - hand over the green box
      - i'd like the green box brought here, fetch it
      - bring me the green box from station a
      - fetch me the green box please
      - 把绿色盒子拿过来
      - 拿给我绿色盒子
      - 把绿盒子带过来
      - 请把绿色方块递给我
      - 帮我把绿色盒子拿来
      - 把绿色的箱子送过来

  - steps: navigate station_a, perceive orange_cylinder, grasp orange_cylinder, navigate home
    said:
      - bring me the orange cylinder
      - fetch the orange can
      - 拿给我橙色圆柱
      - 把橙色圆柱拿过来

  - steps: navigate tool_stand, change_tool suction
    said:
      - change tool to suction
      - change the tool to the suction cup
      - switch tool to vacuum
      - switch to the suction tool
      - use the suction cup
      - use the vacuum gripper
      - mount the suction tool
      - attach the suction gripper
      - equip the vacuum tool
      - swap to suction
      - swap the tool for the suction cup
      - change to the suction cup please
      - could you switch to the vacuum
      - please change the tool to suction
      - switch the tool to suction
      - 换工具为吸盘
      - 请更换工具：吸盘
      - 换成吸盘
      - 换上吸盘
      - 装上真空吸盘
      - 切换到吸盘
      - 使用吸盘
      - 改用吸盘
      - 用吸盘

  - steps: navigate tool_stand, change_tool gripper
    said:
      - change tool to gripper
      - switch back to the gripper
      - use the gripper
      - mount the parallel gripper
      - change the tool to the jaws
      - 换回夹爪
      - 换成夹爪
      - 切换到夹爪
      - 使用抓手

  - steps: stop
    said:
      - stop
      - Stop!
      - halt
      - abort
      - cancel
      - freeze
      - stop now
      - please stop
      - 停
      - 停下
      - 停止
      - 别动

  - steps: navigate tray, place tray
    context: {held: red_cup, at: station_a}
    said:
      - put it on the tray
      - put it in the tray
      - place it into the tray
      - drop it in the tray
      - take it to the tray
      - move it to the tray
      - now put it on the tray
      - carry it over to the tray
      - set it down on the tray
      - 把它放到托盘上
      - 放到托盘
      - 放进托盘里
      - 把它拿到托盘

  - steps: navigate bin_a, place bin_a
    context: {held: red_cup, at: station_a, place: bin_a}
    said:
      - put it there
      - put it over there
      - drop it there
      - take it there
      - 放到那里
      - 把它放在那边
      - 放那儿

  - steps: place station_b
    context: {held: red_cup, at: station_b}
    said:
      - put it here
      - put it down here
      - drop it here
      - place it here please
      - 放在这里
      - 把它放这儿
      - 放这边

  - steps: navigate station_b
    context: {at: station_a, place: station_b}
    said:
      - go there
      - go over there
      - drive there
      - 去那里
      - 去那边

  - steps: navigate station_a, perceive red_cup, grasp red_cup, navigate tray, place tray, navigate station_b, perceive blue_cup, grasp blue_cup, navigate tray, place tray
    said:
      - put the red cup and the blue cup on the tray
      - move the red cup and the blue cup to the tray
      - put the red cup on the tray and then put the blue cup on the tray too
      - take the red cup to the tray, then the blue cup to the tray
      - 把红杯子和蓝杯子放到托盘上
      - 把红色杯子放到托盘，然后把蓝色杯子放到托盘

  - steps: perceive green_box, grasp green_box, navigate bin_b, place bin_b, navigate station_a, perceive yellow_box, grasp yellow_box, navigate bin_b, place bin_b, navigate station_b, perceive red_box, grasp red_box, navigate bin_b, place bin_b
    context: {at: station_a}
    said:
      - put all the boxes in bin b
      - put every box in bin_b
      - move all of the boxes to bin b
      - 把所有的盒子放到B料箱
      - 把全部的盒子都放进B料箱

  - steps: navigate station_a, perceive red_cup, grasp red_cup, navigate station_b
    said:
      - pick up the red cup and go to station b
      - grab the red cup then drive to station b
      - take the red cup, then head to station b
      - 拿起红杯子然后去B工位

  - steps: navigate station_a, perceive yellow_box, inspect yellow_box, perceive yellow_box, grasp yellow_box, navigate bin_b, place bin_b
    said:
      - inspect the yellow box and put it in bin b
      - check the yellow box and then drop it into bin b
      - 检查黄色盒子然后把它放到B料箱

  - steps: navigate station_a
    said:
      - go to station a
      - drive to station a
      - head over to station a please
      - could you move to station a
      - go over to station_a
      - navigate to station a now
      - return to station a
      - 去A工位
      - 到工位A
      - 前往A站
      - 请开到A号工位

  - steps: navigate station_b, perceive blue_cup, grasp blue_cup, navigate station_a, place station_a
    said:
      - move the blue cup to station a
      - put the blue cup on station a
      - take the blue cup over to station a
      - carry the blue mug from station b to station a
      - could you place the blue cup on station a
      - 把蓝杯子放到A工位
      - 把蓝色杯子从B工位搬到A工位
      - 把蓝杯子送到工位A上

  - steps: navigate station_b, perceive red_box
    said:
      - find the red box
      - look for the red block
      - locate the red cube on station b
      - have a look at the red box
      - 找红色盒子
      - 寻找红色方块

  - steps: navigate station_b, perceive red_box, inspect red_box
    said:
      - inspect the red box
      - check the red block please
      - examine the red cube on station b
      - 检查红色盒子
      - 质检红盒子

  - steps: navigate station_a, perceive orange_cylinder
    said:
      - find the orange cylinder
      - where is the orange can? find it
      - look for the orange cylinder please
      - 找橙色圆柱

  # written after the vocabulary was extended, to measure it on phrasings it was not fitted to
  - steps: navigate station_a, perceive red_cup, grasp red_cup, navigate tray, place tray
    said:
      - can you please pop the red cup onto the tray
      - stick the red cup in the tray
      - shift the red cup over to the tray
      - i want the red cup moved to the tray
      - let's get the red cup over to the tray
      - red cup, tray, please
      - put the red cup down on the tray
      - 请将红色杯子放置到托盘
      - 把红色杯子挪到托盘上面去
      - 红杯子拿去托盘
  - steps: navigate station_b, perceive blue_cup, grasp blue_cup, navigate bin_a, place bin_a
    said:
      - toss the blue cup into bin a
      - drop the blue mug off at bin a
      - bin a gets the blue cup
      - 把蓝杯子丢进A料箱
      - 帮忙把蓝色杯子运到A料箱
  - steps: navigate station_b
    said:
      - head on over to station b
      - get over to station b
      - off you go to station b
      - 快去B工位
      - 你去一下B工位吧
  - steps: navigate station_a, perceive yellow_box, inspect yellow_box
    said:
      - give the yellow box a quality check
      - is the yellow box ok? inspect it
      - 看一下黄色盒子有没有问题，检查它
  - steps: navigate tool_stand, change_tool suction
    said:
      - put the suction cup on
      - i need the vacuum tool
      - grab the suction tool from the stand
      - 把工具换成吸盘
  - steps: navigate station_a, perceive green_box, grasp green_box, navigate home
    said:
      - can i have the green box
      - i need the green box, bring it
      - 我要绿色盒子，拿过来

nonsense:
  - sing me a song
  - what time is it
  - fly to the moon
  - pick up the purple elephant
  - make me a coffee
  - dance
  - open the door
  - turn on the lights
  - paint the box blue
  - call my boss
  - how are you
  - delete everything
  - asdfghjkl
  - the the the
  - ""
  - red
  - "?"
  - put the tray
  - go to the kitchen
  - eat the red cup
  - throw the red cup at the wall
  - pick up the green cup
  - 给我唱首歌
  - 今天天气怎么样
  - 飞到月球
  - 打开门
  - 把天空拿过来
  - 吃掉红色杯子
  - 去厨房
  - 把红色杯子扔到托盘上
